use super::*;

fn spec(series: Vec<Series>) -> ChartSpec {
    ChartSpec {
        x_label: "mesh phase [-]".into(),
        y_label: "L [mm]".into(),
        series,
        width: 500.0,
        height: 300.0,
        y_from_zero: true,
        ..ChartSpec::default()
    }
}

fn line(name: &str, x: Vec<f64>, y: Vec<f64>) -> Series {
    Series {
        name: name.into(),
        x,
        y,
        ..Series::default()
    }
}

/// plotters writes each text on its own line between the tags.
fn has_text(svg: &str, t: &str) -> bool {
    svg.contains(&format!(">\n{t}\n</text>"))
}

fn ramp(n: usize) -> (Vec<f64>, Vec<f64>) {
    let x: Vec<f64> = (0..n).map(|i| i as f64 / n as f64).collect();
    let y = x.iter().map(|v| 50.0 + 5.0 * v).collect();
    (x, y)
}

fn figure() -> FigureOptions {
    FigureOptions {
        legend: true,
        ..FigureOptions::default()
    }
}

#[test]
fn svg_has_colours_legend_axis_labels_and_annotations() {
    let (x, y) = ramp(50);
    let mut s1 = line("Stage 1", x.clone(), y.clone());
    s1.color = Some("#1F4E79".into());
    let s2 = line("Stage 2", x, y.iter().map(|v| v + 1.0).collect());
    let mut sp = spec(vec![s1, s2]);
    sp.marks = vec![
        Mark {
            series: 0,
            index: 10,
            label: Some("f_m1".into()),
            shape: Shape::None,
            ..Mark::default()
        },
        Mark {
            series: 1,
            index: 0,
            label: Some("min".into()),
            kind: Some("argmin".into()),
            ..Mark::default()
        },
    ];
    let (svg, frame) = svg(sp, &figure()).unwrap();
    assert!(svg.starts_with("<svg"), "{}", &svg[..40]);
    assert!(svg.contains("mesh phase [-]") && svg.contains("L [mm]"));
    // The series' own colour and the palette's second colour, on lines and on legend keys.
    assert!(
        svg.matches("stroke=\"#1F4E79\"").count() >= 2,
        "series 1 line + legend key"
    );
    assert!(
        svg.matches("stroke=\"#D62728\"").count() >= 3,
        "series 2 line + legend key + ring"
    );
    assert!(
        has_text(&svg, "Stage 1") && has_text(&svg, "Stage 2"),
        "legend entries"
    );
    assert_eq!(frame.legend_entries, 2);
    assert!(has_text(&svg, "f_m1") && has_text(&svg, "min"));
    assert_eq!(frame.labels.len(), 2);
    assert_eq!(
        frame.markers.len(),
        1,
        "the shape-none mark draws no circle"
    );
    assert_eq!(frame.markers[0].kind.as_deref(), Some("argmin"));
    assert_eq!(frame.series[0].color, "#1F4E79");
    assert_eq!(frame.series[1].color, "#D62728");
    assert_eq!((frame.x_unit.as_str(), frame.y_unit.as_str()), ("-", "mm"));
    // The y axis starts at zero (y_from_zero) and the figure is the plot plus the legend row.
    assert_eq!(frame.y_range[0], 0.0);
    assert!(
        frame.height_px > 300.0 && frame.height_px < 330.0,
        "{}",
        frame.height_px
    );
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
}

#[test]
fn the_page_chart_has_no_legend_in_the_image() {
    let (x, y) = ramp(20);
    let (svg, frame) = svg(
        spec(vec![
            line("Stage 1", x.clone(), y.clone()),
            line("Stage 2", x, y),
        ]),
        &FigureOptions::default(),
    )
    .unwrap();
    assert_eq!(frame.legend_entries, 0);
    assert!(!has_text(&svg, "Stage 1"));
    assert_eq!(frame.height_px, 300.0);
    // The legend from the frame instead: names and styles.
    assert_eq!(frame.series.iter().filter(|k| k.legend).count(), 2);
}

#[test]
fn non_finite_points_are_dropped() {
    let x = vec![0.0, 1.0, f64::NAN, 3.0, 4.0, 5.0];
    let y = vec![1.0, f64::INFINITY, 2.0, 3.0, f64::NEG_INFINITY, 2.5];
    let (svg, frame) = svg(spec(vec![line("s", x, y)]), &figure()).unwrap();
    assert_eq!(frame.series[0].points, 3);
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
    assert_eq!(frame.x_range, [0.0, 5.0]);
    // y: 0 (from zero) … 3 + 6 % padding.
    assert!(
        (frame.y_range[1] - 3.18).abs() < 1e-12,
        "{:?}",
        frame.y_range
    );
}

#[test]
fn empty_and_degenerate_data_give_valid_charts() {
    for (x, y) in [
        (vec![], vec![]),
        (vec![0.0, 1.0], vec![3.0, 3.0]),
        (vec![2.0, 2.0], vec![1.0, 5.0]),
        (vec![f64::NAN], vec![1.0]),
        (vec![1.0], vec![1.0]),
    ] {
        for sc in [YScale::Linear, YScale::Log] {
            let mut sp = spec(vec![line("s", x.clone(), y.clone())]);
            sp.y_scale = sc;
            let (svg, f) = svg(sp, &figure()).unwrap();
            assert!(
                svg.starts_with("<svg") && !svg.contains("NaN") && !svg.contains("inf"),
                "{svg}"
            );
            assert!(
                f.x_range[1] > f.x_range[0] && f.y_range[1] > f.y_range[0],
                "{x:?} {y:?}: {f:?}"
            );
            assert!(f.plot.right_px > f.plot.left_px && f.plot.bottom_px > f.plot.top_px);
        }
    }
    // No series at all.
    let (svg, f) = svg(spec(vec![]), &figure()).unwrap();
    assert!(svg.starts_with("<svg") && f.series.is_empty() && f.x_range == [0.0, 1.0]);
}

#[test]
fn malformed_specs_are_typed_errors() {
    let e = Chart::new(spec(vec![line("s", vec![0.0, 1.0], vec![1.0])]))
        .err()
        .unwrap();
    assert_eq!(
        e,
        PlotError::LengthMismatch {
            series: 0,
            x_len: 2,
            y_len: 1
        }
    );
    assert_eq!(e.name(), "chart.series[0].y");
    let mut s = line("s", vec![0.0], vec![1.0]);
    s.color = Some("blue".into());
    let e = Chart::new(spec(vec![s])).err().unwrap();
    assert_eq!(e.name(), "chart.series[0].color");
    let mut sp = spec(vec![line("s", vec![0.0], vec![1.0])]);
    sp.marks = vec![Mark {
        series: 3,
        ..Mark::default()
    }];
    assert_eq!(
        Chart::new(sp).err().unwrap().name(),
        "chart.marks[0].series"
    );
    let mut sp = spec(vec![]);
    sp.y_db = Some(DbScale {
        reference: 0.0,
        range_db: 100.0,
    });
    assert_eq!(Chart::new(sp).err().unwrap().name(), "chart.y_db.reference");
    // A mark on a dropped (non-finite) point, or past the end, is left out, not an error.
    let mut sp = spec(vec![line("s", vec![0.0, f64::NAN], vec![1.0, 2.0])]);
    sp.marks = vec![
        Mark {
            series: 0,
            index: 1,
            ..Mark::default()
        },
        Mark {
            series: 0,
            index: 9,
            ..Mark::default()
        },
    ];
    let (_, f) = svg(sp, &figure()).unwrap();
    assert!(f.markers.is_empty());
}

#[test]
fn the_spec_reads_from_json_as_the_page_sends_it() {
    let sp: ChartSpec = serde_json::from_str(
        r##"{"x_label":"n [rpm]","y_label":"F [N]","width":400,"height":250,
            "series":[{"name":"a","x":[0,1,2],"y":[1,2,3],"color":"#d9822b","dash":[6,4]},{"name":"b","x":[0,1],"y":[2,2]}],
            "marks":[{"series":0,"index":2,"label":"min","kind":"argmin"}]}"##,
    )
    .unwrap();
    let (svg, f) = svg(sp, &figure()).unwrap();
    assert_eq!(f.series[0].color, "#D9822B");
    assert_eq!(f.series[0].dash, Some([6.0, 4.0]));
    assert_eq!(f.series[0].points, 3);
    assert!(svg.contains("#D9822B"));
}

#[test]
fn dashed_series_are_drawn_in_dashes() {
    let (x, y) = ramp(40);
    let mut dashed = line("dashed", x.clone(), y.clone());
    dashed.color = Some("#112233".into());
    dashed.dash = Some(vec![6.0, 4.0]);
    let mut solid = line("solid", x, y.iter().map(|v| v + 2.0).collect());
    solid.color = Some("#445566".into());
    let (svg, _) = svg(spec(vec![dashed, solid]), &figure()).unwrap();
    let d = svg.matches("stroke=\"#112233\"").count();
    let s = svg.matches("stroke=\"#445566\"").count();
    // ~440 px of line in 10 px periods: dozens of dashes; the solid line is one path + legend key.
    assert!(d > 20, "{d} dashes");
    assert_eq!(s, 2);
}

#[test]
fn front_series_is_painted_last_and_fill_is_under_its_line() {
    let (x, y) = ramp(10);
    let mut a = line("a", x.clone(), y.clone());
    a.color = Some("#AA0000".into());
    a.front = Some(true);
    let mut b = line("b", x, y);
    b.color = Some("#00AA00".into());
    b.fill = Some("#FFFFFF".into());
    b.fill_to = Some(50.0);
    let mut sp = spec(vec![a, b]);
    sp.y_from_zero = false;
    let (svg, f) = svg(sp, &FigureOptions::default()).unwrap();
    assert_eq!((f.series[0].paint_order, f.series[1].paint_order), (1, 0));
    let pa = svg.find("stroke=\"#AA0000\"").unwrap();
    let pb = svg.find("stroke=\"#00AA00\"").unwrap();
    assert!(pb < pa, "b painted first");
    let fill = svg.find("<polygon").expect("fill polygon");
    assert!(fill < pb, "fill under its line");
}

#[test]
fn db_axis_is_20_log10_with_a_shared_floor() {
    let mut sp = spec(vec![line("a", vec![0.0, 1.0, 2.0], vec![1e-6, 1e-5, 0.0])]);
    sp.y_db = Some(DbScale {
        reference: 1e-6,
        range_db: 60.0,
    });
    sp.y_label = "DTE [dB re 1 µm]".into();
    let mut c = Chart::new(sp).unwrap();
    let mut buf = String::new();
    let b = backend::Measured {
        inner: backend::Inner::Svg(SVGBackend::with_string(&mut buf, (500, 300))),
        measure: &backend::TableMeasure,
        kind: Kind::Svg,
    };
    let f = c
        .draw(
            &b.into_drawing_area(),
            Kind::Svg,
            &backend::TableMeasure,
            &FigureOptions::default(),
        )
        .unwrap();
    assert_eq!(f.y_unit, "dB re 1 µm");
    // 0 dB, 20 dB, and the zero at the floor 20 − 60 = −40 dB; not forced to start at zero.
    let x_px = |x: f64| f.plot.left_px + x / 2.0 * (f.plot.right_px - f.plot.left_px);
    let v = |x: f64| c.readout(x_px(x)).unwrap().samples[0].value;
    assert!(
        (v(0.0) - 0.0).abs() < 1e-9 && (v(1.0) - 20.0).abs() < 1e-9 && (v(2.0) + 40.0).abs() < 1e-9
    );
    assert!(f.y_range[0] < -40.0 && f.y_range[1] > 20.0);
}

#[test]
fn log_axis_drops_non_positive_points() {
    let mut sp = spec(vec![line(
        "a",
        vec![0.0, 1.0, 2.0, 3.0],
        vec![1.0, 0.0, -1.0, 100.0],
    )]);
    sp.y_scale = YScale::Log;
    let (_, f) = svg(sp, &figure()).unwrap();
    assert!(f.y_log);
    assert_eq!(f.series[0].points, 2);
    assert!(f.y_range[0] > 0.0 && f.y_range[0] < 1.0 && f.y_range[1] > 100.0);
}

#[test]
fn readout_gives_the_nearest_sample_of_each_series() {
    let x: Vec<f64> = (0..=10).map(|i| i as f64).collect();
    let ya: Vec<f64> = x.iter().map(|v| v * v).collect();
    let yb: Vec<f64> = x.iter().map(|v| 100.0 - v).collect();
    let mut b = line("b", x.clone(), yb);
    b.readout = Some(ReadoutScale {
        offset: 100.0,
        factor: -2.0,
        unit: Some("µm".into()),
    });
    let mut c = Chart::new(spec(vec![line("a", x, ya), b])).unwrap();
    assert!(c.readout(100.0).is_none(), "no frame before the first draw");
    let (w, h) = c.figure_size(&FigureOptions::default(), &backend::TableMeasure);
    let mut buf = String::new();
    let f = {
        let b = backend::Measured {
            inner: backend::Inner::Svg(SVGBackend::with_string(&mut buf, (w as u32, h as u32))),
            measure: &backend::TableMeasure,
            kind: Kind::Svg,
        };
        c.draw(
            &b.into_drawing_area(),
            Kind::Svg,
            &backend::TableMeasure,
            &FigureOptions::default(),
        )
        .unwrap()
    };
    // An export (here with a caption above the plot) does not move the readout's frame.
    let caption = FigureOptions {
        caption: "a caption".into(),
        ..FigureOptions::default()
    };
    let (_, fe) = c.svg(&caption, &backend::TableMeasure).unwrap();
    assert!(fe.plot.top_px > f.plot.top_px);
    assert_eq!(c.frame(), Some(&f));
    let p = f.plot;
    let at = |x: f64| p.left_px + x / 10.0 * (p.right_px - p.left_px);
    // 6.4 → the sample at 6, 6.6 → 7.
    let r = c.readout(at(6.4)).unwrap();
    assert!((r.x - 6.4).abs() < 1e-9);
    assert_eq!(r.x_unit, "-");
    assert_eq!(
        (
            r.samples[0].index,
            r.samples[0].value,
            r.samples[0].unit.as_str()
        ),
        (6, 36.0, "mm")
    );
    assert_eq!(
        (
            r.samples[1].index,
            r.samples[1].value,
            r.samples[1].unit.as_str()
        ),
        (6, 12.0, "µm")
    );
    assert_eq!(c.readout(at(6.6)).unwrap().samples[0].index, 7);
    // The sample's pixel: x at 6 → at(6); y = 36 on 0 … 106 (6 % pad) from the bottom.
    let s = &r.samples[0];
    assert!((s.x_px - at(6.0)).abs() < 1e-9);
    let t = 36.0 / f.y_range[1];
    assert!((s.y_px - (p.bottom_px + t * (p.top_px - p.bottom_px))).abs() < 1e-9);
    assert!(c.readout(p.left_px - 50.0).is_none() && c.readout(f64::NAN).is_none());
}

#[test]
fn figure_caption_and_footer_wrap_inside_the_width() {
    let (x, y) = ramp(10);
    let opts = FigureOptions {
        legend: true,
        caption: "Mesh stiffness k(t) over 4 stage-1 mesh periods of both stages, drawn in the time domain".into(),
        footer: "geardyn v0.1.0 · chart: tvms-time · computed 2026-12-15T12:00:00Z · full parameters embedded in this file".into(),
        metadata: Some("{\"a\":\"<b>\"}".into()),
        ..FigureOptions::default()
    };
    let mut sp = spec(vec![line("Stage 1", x, y)]);
    sp.width = 320.0;
    let c = Chart::new(sp).unwrap();
    let m = backend::TableMeasure;
    let lay = c.layout(&opts, &m);
    assert!(
        lay.cap_lines.len() >= 2 && lay.foot_lines.len() >= 2,
        "{:?} {:?}",
        lay.cap_lines,
        lay.foot_lines
    );
    for l in &lay.cap_lines {
        assert!(m.text_size(l, 13.0, true).0 <= 300.0, "{l}");
    }
    for l in &lay.foot_lines {
        assert!(m.text_size(l, 10.0, false).0 <= 300.0, "{l}");
    }
    let (svg, f) = c.svg(&opts, &m).unwrap();
    assert!(svg.contains(
        "<metadata id=\"geardyn-provenance\">{&quot;a&quot;:&quot;&lt;b&gt;&quot;}</metadata>"
    ));
    assert_eq!(f.height_px, c.figure_size(&opts, &m).1);
    assert!(f.plot.top_px > lay.top, "the plot sits under the caption");
}

#[test]
fn scale_bar_is_drawn_with_its_label() {
    let (x, y) = ramp(10);
    let mut sp = spec(vec![line("s", x, y)]);
    sp.scale_bar = Some(ScaleBar {
        x: None,
        y0: 10.0,
        y1: 20.0,
        label: "2 µm".into(),
    });
    let (svg, f) = svg(sp, &figure()).unwrap();
    assert!(has_text(&svg, "2 µm"));
    let l = f
        .labels
        .iter()
        .find(|l| l.kind.as_deref() == Some("scale_bar"))
        .unwrap();
    assert!(l.x_px < f.plot.right_px && l.x_px > f.plot.left_px);
}

#[test]
fn ticks_print_the_decimals_the_step_needs() {
    let f = tick_formatter(3000.0);
    assert_eq!(
        (f(1500.0), f(250.0), f(-0.0)),
        ("1500".into(), "250".into(), "0".into())
    );
    let f = tick_formatter(0.02);
    assert_eq!(f(0.0125), "0.0125");
    assert_eq!(f(0.01), "0.01");
}

fn heat_spec(values: Vec<Option<f64>>) -> ChartSpec {
    ChartSpec {
        x_label: "face width b [mm]".into(),
        y_label: "roll [mm]".into(),
        width: 500.0,
        height: 300.0,
        heatmap: Some(HeatMap {
            x: vec![0.0, 10.0, 20.0, 30.0],
            y: vec![1.0, 2.0, 3.0],
            values,
            value_label: "w [N/mm]".into(),
            range: None,
            points: vec![HeatPoint {
                x: 20.0,
                y: 2.0,
                label: "optimum ★".into(),
                kind: Some("optimum".into()),
            }],
            flagged: vec![],
        }),
        ..ChartSpec::default()
    }
}

fn ramp_values() -> Vec<Option<f64>> {
    (0..12).map(|k| Some(100.0 + 10.0 * k as f64)).collect()
}

/// Count of `<rect` elements filled with `colour` (`#RRGGBB` as plotters writes it).
fn rects_filled(svg: &str, colour: &str) -> usize {
    svg.lines()
        .filter(|l| l.contains("<rect") && l.contains(&format!("fill=\"{colour}\"")))
        .count()
}

#[test]
fn heatmap_svg_has_every_cell_the_colour_bar_and_the_points() {
    let (svg, frame) = super::svg(heat_spec(ramp_values()), &figure()).unwrap();
    let hf = frame.heatmap.clone().expect("a heat-map frame");
    assert_eq!(
        (hf.nx, hf.ny, hf.cells_drawn, hf.cells_missing),
        (4, 3, 12, 0)
    );
    assert_eq!(hf.value_range, [100.0, 210.0]);
    assert_eq!(hf.value_unit, "N/mm");
    // The lowest and the highest cell: the ends of viridis.
    assert_eq!(rects_filled(&svg, &hex(heatmap::viridis(0.0))), 1);
    assert_eq!(rects_filled(&svg, &hex(heatmap::viridis(1.0))), 1);
    // Cell (ix 1, iy 2) = 100 + 10·9 = 190 → t = 90/110.
    assert_eq!(rects_filled(&svg, &hex(heatmap::viridis(90.0 / 110.0))), 1);
    // Axes span the cells exactly: edges halfway between centres, half a step outside.
    assert_eq!(frame.x_range, [-5.0, 35.0]);
    assert_eq!(frame.y_range, [0.5, 3.5]);
    // The colour bar right of the plot, its range and label as text, the point's label.
    assert!(hf.bar.left_px > frame.plot.right_px && hf.bar.right_px < frame.width_px);
    assert!(has_text(&svg, "100") && has_text(&svg, "210"), "bar ends");
    assert!(has_text(&svg, "w [N/mm]"));
    assert!(has_text(&svg, "optimum ★"));
    let l = frame
        .labels
        .iter()
        .find(|l| l.kind.as_deref() == Some("optimum"));
    assert!(l.is_some(), "point label placed: {:?}", frame.labels);
}

#[test]
fn missing_heatmap_cells_are_hatched_not_coloured() {
    let full = super::svg(heat_spec(ramp_values()), &figure()).unwrap().0;
    let mut v = ramp_values();
    v[0] = None;
    v[5] = Some(f64::NAN);
    let (svg, frame) = super::svg(heat_spec(v), &figure()).unwrap();
    let hf = frame.heatmap.unwrap();
    assert_eq!((hf.cells_drawn, hf.cells_missing), (10, 2));
    assert_eq!(
        rects_filled(&svg, "#ECECEC"),
        2,
        "grey ground of the 2 missing cells"
    );
    assert_eq!(rects_filled(&full, "#ECECEC"), 0);
    let hatch = |t: &str| t.matches("stroke=\"#969696\"").count();
    assert!(hatch(&svg) >= 2 * 4, "hatch lines: {}", hatch(&svg));
    assert_eq!(hatch(&full), 0);
    // The range comes from the finite values only (110 … 210).
    assert_eq!(hf.value_range, [110.0, 210.0]);
    assert!(!svg.contains("NaN"));
}

#[test]
fn flagged_heatmap_cells_keep_their_colour_under_a_cross_hatch() {
    let full = super::svg(heat_spec(ramp_values()), &figure()).unwrap().0;
    let mut spec = heat_spec(ramp_values());
    let h = spec.heatmap.as_mut().unwrap();
    h.values[0] = None; // missing and flagged: stays a missing (grey-hatched) cell
    h.flagged = (0..12).map(|k| k == 0 || k == 4 || k == 11).collect();
    let (svg, frame) = super::svg(spec, &figure()).unwrap();
    let hf = frame.heatmap.unwrap();
    assert_eq!(
        (hf.cells_drawn, hf.cells_missing, hf.cells_flagged),
        (11, 1, 2)
    );
    // Flagged cells keep their colour: cell 11 (the highest, 210) is still viridis(1).
    assert_eq!(rects_filled(&svg, &hex(heatmap::viridis(1.0))), 1);
    assert_eq!(rects_filled(&svg, "#ECECEC"), 1);
    // The cross-hatch: dark lines over white ones, none on the unflagged map.
    let flag = |t: &str| t.matches("stroke=\"#282828\"").count();
    assert!(flag(&svg) >= 2 * 3, "flag hatch lines: {}", flag(&svg));
    assert_eq!(flag(&full), 0);
    // The readout names the flag; a flag list of the wrong length is a typed error.
    let mut spec = heat_spec(ramp_values());
    spec.heatmap.as_mut().unwrap().flagged = vec![true; 5];
    assert!(
        matches!(Chart::new(spec), Err(PlotError::Invalid { name, .. }) if name == "heatmap.flagged")
    );
}

#[test]
fn heatmap_readout_gives_the_cell_under_the_cursor() {
    let mut chart = Chart::new(heat_spec(ramp_values())).unwrap();
    assert!(
        chart.readout_at(100.0, Some(100.0)).is_none(),
        "before a draw"
    );
    let frame = {
        // svg() does not keep the frame (exports); draw() does.
        let mut buf = String::new();
        let (w, h) = chart.figure_size(&FigureOptions::default(), &backend::TableMeasure);
        let b = backend::Measured {
            inner: backend::Inner::Svg(SVGBackend::with_string(&mut buf, (w as u32, h as u32))),
            measure: &backend::TableMeasure,
            kind: backend::Kind::Svg,
        };
        let root = b.into_drawing_area();
        chart
            .draw(
                &root,
                backend::Kind::Svg,
                &backend::TableMeasure,
                &FigureOptions::default(),
            )
            .unwrap()
    };
    let p = frame.plot;
    let px = |x: f64| p.left_px + (x + 5.0) / 40.0 * (p.right_px - p.left_px);
    let py = |y: f64| p.bottom_px - (y - 0.5) / 3.0 * (p.bottom_px - p.top_px);
    // x = 13 lies in the cell of centre 10 (edges 5…15), y = 2.9 in the one of centre 3.
    let r = chart.readout_at(px(13.0), Some(py(2.9))).unwrap();
    let c = r.cell.unwrap();
    assert_eq!((c.ix, c.iy, c.x, c.y), (1, 2, 10.0, 3.0));
    assert_eq!(c.value, Some(190.0));
    assert_eq!(c.unit, "N/mm");
    assert!(!c.flagged);
    // Just across the edge x = 15 → the next cell.
    let c = chart
        .readout_at(px(15.2), Some(py(2.9)))
        .unwrap()
        .cell
        .unwrap();
    assert_eq!((c.ix, c.iy, c.value), (2, 2, Some(200.0)));
    // Without y (the line-chart call) there is no cell; off the cells, none either.
    assert!(chart.readout(px(13.0)).unwrap().cell.is_none());
    assert!(chart
        .readout_at(px(13.0), Some(p.top_px - 15.0))
        .unwrap()
        .cell
        .is_none());
}

#[test]
fn malformed_heatmaps_are_typed_errors() {
    let err = |f: &dyn Fn(&mut HeatMap)| {
        let mut s = heat_spec(ramp_values());
        f(s.heatmap.as_mut().unwrap());
        match Chart::new(s) {
            Err(PlotError::Invalid { name, .. }) => name,
            other => panic!("expected Invalid, got {:?}", other.err()),
        }
    };
    assert_eq!(
        err(&|h| h.values.pop().map(|_| ()).unwrap()),
        "heatmap.values"
    );
    assert_eq!(err(&|h| h.x[2] = f64::INFINITY), "heatmap.x[2]");
    assert_eq!(err(&|h| h.y[1] = f64::NAN), "heatmap.y[1]");
    assert_eq!(err(&|h| h.x[3] = 20.0), "heatmap.x[3]");
    assert_eq!(err(&|h| h.y.clear()), "heatmap.y");
    assert_eq!(err(&|h| h.range = Some([5.0, 5.0])), "heatmap.range");
    assert_eq!(err(&|h| h.points[0].x = f64::NAN), "heatmap.points[0]");
    let mut s = heat_spec(ramp_values());
    s.y_scale = YScale::Log;
    assert!(matches!(Chart::new(s), Err(PlotError::Invalid { name, .. }) if name == "y_scale"));
    // As the page sends it: JSON nulls are missing cells.
    let s: ChartSpec = serde_json::from_str(
        r#"{"x_label":"a [mm]","y_label":"b [mm]","heatmap":{"x":[1,2],"y":[1],"values":[3,null],"value_label":"v [µm]"}}"#,
    )
    .unwrap();
    let (_, f) = super::svg(s, &figure()).unwrap();
    assert_eq!(f.heatmap.unwrap().cells_missing, 1);
}

#[test]
fn heatmap_svg_for_a_look() {
    // Writes target/heatmap-look.svg (a picture to look at, and the test fails on a bad draw).
    let mut v = ramp_values();
    v[3] = None;
    let (svg, _) = super::svg(heat_spec(v), &figure()).unwrap();
    std::fs::write(
        concat!(env!("CARGO_MANIFEST_DIR"), "/target/heatmap-look.svg"),
        &svg,
    )
    .unwrap();
    assert!(svg.starts_with("<svg"));
}

#[test]
fn viridis_ends_and_middle_are_matplotlibs() {
    assert_eq!(heatmap::viridis(0.0), RGBColor(68, 1, 84));
    assert_eq!(heatmap::viridis(0.5), RGBColor(33, 144, 141));
    assert_eq!(heatmap::viridis(1.0), RGBColor(253, 231, 37));
    assert_eq!(heatmap::viridis(-1.0), heatmap::viridis(0.0));
    assert_eq!(heatmap::viridis(f64::NAN), heatmap::viridis(0.0));
}

#[test]
fn heatmap_point_labels_sit_on_a_box_that_contrasts_with_their_cell() {
    // The point (20, 2) is cell (ix 2, iy 1) = values[6]; the range is fixed at [100, 210].
    let draw = |v6: f64| {
        let mut v = ramp_values();
        v[6] = Some(v6);
        let mut spec = heat_spec(v);
        spec.heatmap.as_mut().unwrap().range = Some([100.0, 210.0]);
        super::svg(spec, &figure()).unwrap()
    };
    let label = |f: &Frame| {
        f.labels
            .iter()
            .find(|l| l.kind.as_deref() == Some("optimum"))
            .cloned()
            .expect("the point's label")
    };
    let text_fill = |svg: &str| {
        // plotters writes `<text … fill="#RRGGBB">`, the text on the next line
        let lines: Vec<&str> = svg.lines().collect();
        let k = lines.iter().position(|l| l.contains("optimum ★")).unwrap();
        let open = lines[..k]
            .iter()
            .rev()
            .find(|l| l.contains("<text"))
            .unwrap();
        open.split("fill=\"").nth(1).unwrap()[..7].to_string()
    };
    let (white, ink) = (hex(WHITE), hex(INK));
    // Dark cell (viridis 0, luminance 0.019): a white box, ink text.
    let (dark_svg, dark) = draw(100.0);
    let l = label(&dark);
    assert_eq!(
        (l.background.as_deref(), l.color.as_str()),
        (Some(white.as_str()), ink.as_str())
    );
    assert_eq!(text_fill(&dark_svg), ink);
    // Light cell (viridis 1, luminance 0.78): an ink box, white text.
    let (light_svg, light) = draw(210.0);
    let l = label(&light);
    assert_eq!(
        (l.background.as_deref(), l.color.as_str()),
        (Some(ink.as_str()), white.as_str())
    );
    assert_eq!(text_fill(&light_svg), white);
    // The box is drawn: one white rectangle more on the dark cell, one ink rectangle more on the light.
    assert_eq!(
        rects_filled(&dark_svg, &white),
        rects_filled(&light_svg, &white) + 1
    );
    assert_eq!(
        rects_filled(&light_svg, &ink),
        rects_filled(&dark_svg, &ink) + 1
    );
    // The choice is the colour of larger WCAG contrast: white over viridis below mid-teal, ink above.
    assert_eq!(heatmap::label_colours(heatmap::viridis(0.0)), (WHITE, INK));
    assert_eq!(
        heatmap::label_colours(heatmap::viridis(0.375)),
        (WHITE, INK)
    );
    assert_eq!(
        heatmap::label_colours(heatmap::viridis(0.625)),
        (INK, WHITE)
    );
    assert_eq!(heatmap::label_colours(heatmap::viridis(1.0)), (INK, WHITE));
    assert_eq!(
        heatmap::label_colours(RGBColor(236, 236, 236)),
        (INK, WHITE)
    );
}
