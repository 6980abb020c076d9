// Share links on the page (the format is in www/share.js): "Copy link" writes the whole input state
// into `#s=1.…`; opening such a link (or pasting one: hashchange) lays its parameters over the preset
// and validates them as typed input. A link that cannot be read says why and leaves the preset loaded.

import {
  encodeState, decodeHash, isShareHash, overlayOnPreset, isPlainObject, LinkError, TABS, OPTION_CONTROLS,
} from './share.js';
import { $, showAppError } from './page.js';

export class ShareLinks {
  /**
   * @param {object} o
   * @param {import('./form.js').ParamsForm} o.form
   * @param {import('./tabs.js').Tabs} o.tabs
   * @param {HTMLSelectElement} o.presetSel
   * @param {string[]} o.presetNames
   * @param {string} o.defaultPreset
   * @param {(name: string) => object} o.loadPreset
   * @param {() => void} o.schedule  recompute after the form was set from a link
   */
  constructor({ form, tabs, presetSel, presetNames, defaultPreset, loadPreset, schedule }) {
    this.form = form;
    this.tabs = tabs;
    this.presetSel = presetSel;
    this.presetNames = presetNames;
    this.defaultPreset = defaultPreset;
    this.loadPreset = loadPreset;
    this.linkMsg = $('#link-msg');
    this.linkMsg.querySelector('button').addEventListener('click', () => { this.linkMsg.hidden = true; });
    window.addEventListener('hashchange', () => {
      if (!isShareHash(location.hash)) return;
      this.restore(location.hash).then(schedule, (e) => showAppError(`Could not open the link: ${e.message}`));
    });
    this.#wireCopy();
  }

  #showLinkMsg(/** @type {string} */ text) {
    this.linkMsg.querySelector('.text').textContent = text;
    this.linkMsg.hidden = !text;
  }

  #optionState() {
    /** @type {Record<string, string | boolean>} */
    const o = {};
    for (const id of OPTION_CONTROLS) {
      const e = document.getElementById(id);
      if (e instanceof HTMLInputElement && e.type === 'checkbox') o[id] = e.checked;
      else if (e instanceof HTMLSelectElement) o[id] = e.value;
    }
    return o;
  }

  state() {
    return { p: this.form.read().params, t: this.tabs.current(), o: this.#optionState(), pr: this.presetSel.value };
  }

  /** Apply a decoded (untrusted) state object; returns a list of notes for the person. */
  #apply(raw) {
    const notes = [];
    const names = Array.isArray(this.presetNames) ? this.presetNames : [];
    const pr = typeof raw.pr === 'string' && names.includes(raw.pr) ? raw.pr : this.defaultPreset;
    this.presetSel.value = pr;
    const base = this.loadPreset(pr);
    if (isPlainObject(raw.p)) {
      const { params, problems } = overlayOnPreset(base, raw.p);
      if (problems.length) notes.push(`Some parts of the link had the wrong shape and were taken from the preset: ${problems.slice(0, 5).join(', ')}${problems.length > 5 ? ', …' : ''}.`);
      this.form.setParams(params);
    } else {
      notes.push('The link holds no parameter set; the preset is loaded.');
      this.form.setParams(base);
    }
    if (isPlainObject(raw.o)) {
      for (const id of OPTION_CONTROLS) {
        if (!Object.prototype.hasOwnProperty.call(raw.o, id)) continue;
        const v = raw.o[id];
        const e = document.getElementById(id);
        if (e instanceof HTMLInputElement && e.type === 'checkbox' && typeof v === 'boolean') {
          if (e.checked !== v) {
            e.checked = v;
            e.dispatchEvent(new Event('change'));
          }
        } else if (e instanceof HTMLSelectElement && typeof v === 'string' && [...e.options].some((op) => op.value === v)) {
          if (e.value !== v) {
            e.value = v;
            e.dispatchEvent(new Event('change'));
          }
        }
      }
    }
    const tab = typeof raw.t === 'string' && TABS.includes(raw.t) ? this.tabs.byPanel(`tab-${raw.t}`) : null;
    this.tabs.select(tab ?? this.tabs.tabs[0], false, false);
    return notes;
  }

  /** Read `hash` as a share link: restore it, or say why not (the preset stays loaded). */
  async restore(/** @type {string} */ hash) {
    let raw;
    try {
      raw = await decodeHash(hash);
    } catch (e) {
      const why = e instanceof LinkError ? e.message : 'it could not be read';
      const preset = this.presetSel.value || this.defaultPreset;
      this.form.setParams(this.loadPreset(preset));
      this.#showLinkMsg(`This share link could not be opened: ${why}. The preset “${preset}” is loaded instead.`);
      return false;
    }
    const notes = this.#apply(raw);
    this.#showLinkMsg(notes.length
      ? `Opened a share link. ${notes.join(' ')} Values the core rejects are marked at their fields.`
      : '');
    return true;
  }

  #wireCopy() {
    const shareBox = $('#share-box');
    const shareUrl = /** @type {HTMLInputElement} */ ($('#share-url'));
    const shareText = shareBox.querySelector('.share-msg');
    $('#share-close').addEventListener('click', () => { shareBox.hidden = true; });
    $('#copy-link').addEventListener('click', async () => {
      let url;
      try {
        const frag = await encodeState(this.state());
        url = `${location.href.split('#')[0]}#${frag}`;
      } catch (e) {
        showAppError(`Could not make the link: ${e.message}`);
        return;
      }
      history.replaceState(null, '', url);
      shareUrl.value = url;
      shareBox.hidden = false;
      shareBox.dataset.copied = 'false';
      const invalid = this.form.read().errors.length ? ' (fields with errors keep their last valid value)' : '';
      try {
        if (!navigator.clipboard || !window.isSecureContext) throw new Error('no clipboard');
        await navigator.clipboard.writeText(url);
        shareBox.dataset.copied = 'true';
        shareText.textContent = `Link copied to the clipboard${invalid}:`;
      } catch {
        shareText.textContent = `Copy this link${invalid}:`;
      }
      shareUrl.focus();
      shareUrl.select();
    });
  }
}

export { isShareHash };
