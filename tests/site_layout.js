// The layout of a page as a reader sees it, in the text column (article.bd-article). Called by
// tests/test_site.py with [screen width, desktop?, dark mode?]; returns the problems found:
// - the page is wider than the screen;
// - an element leaves the column without a box of its own that scrolls sideways (overflow-x
//   auto or scroll), or is cut off by a box that clips (overflow hidden); MathJax formulas are
//   measured as a whole;
// - on the desktop, a verdict of a proof table is outside the column (or needs scrolling);
// - a MathJax error; a control character in the text (a tab is one outside <pre>);
// - in dark mode, an image of the text without a light backing of its own.
([screen, desktop, dark]) => {
  const problems = [];
  // the text column; the search page has none of its own, its main area stands in for it
  const col = document.querySelector('article.bd-article') || document.querySelector('main');
  const css = e => getComputedStyle(e);
  const cr = col.getBoundingClientRect();
  const left = cr.left + parseFloat(css(col).paddingLeft) - 1;
  const right = cr.right - parseFloat(css(col).paddingRight) + 1;
  const name = e => {
    const t = [...(e.innerText || e.textContent || '').replace(/\s+/g, ' ').trim()].slice(0, 60).join('');
    const c = typeof e.className === 'string' && e.className.trim() ? '.' + e.className.trim().split(/\s+/)[0] : '';
    return `<${e.tagName.toLowerCase()}${c}> "${t}"`;
  };
  const width = Math.max(document.documentElement.scrollWidth, document.body.scrollWidth, innerWidth);
  if (width > screen + 1) problems.push(`the page is ${width} px wide on a ${screen} px screen`);
  const items = [...col.querySelectorAll('*')].filter(e => {
    const formula = e.parentElement.closest('mjx-container');
    return !formula || (e.tagName === 'MJX-MATH' && e.parentElement === formula);
  });
  for (const e of items) {
    const r = e.getBoundingClientRect();
    if (r.width === 0 || r.height === 0 || css(e).visibility === 'hidden') continue;
    let clip = null;
    for (let s = e.parentElement; s && s !== col; s = s.parentElement)
      if (css(s).overflowX !== 'visible') { clip = s; break; }
    if (clip === null) {
      if (r.left < left || r.right > right)
        problems.push(`${name(e)} is ${Math.round(r.width)} px wide and leaves the ` +
                      `${Math.round(right - left)} px column, with no scroll box of its own`);
    } else if (!['auto', 'scroll'].includes(css(clip).overflowX)) {
      const b = clip.getBoundingClientRect();
      if (r.left < b.left - 1 || r.right > b.right + 1)
        problems.push(`${name(e)} is cut off by ${name(clip)}`);
    }
  }
  for (const t of col.querySelectorAll('table')) {
    const heads = [...t.querySelectorAll('thead th')].map(th => th.innerText.trim().toLowerCase());
    const k = heads.includes('verdict') ? heads.indexOf('verdict') : heads.indexOf('result');
    if (!desktop || !heads.includes('statement') || k < 0) continue;
    let visible = right;
    for (let s = t.parentElement; s && s !== col; s = s.parentElement)
      if (css(s).overflowX !== 'visible') visible = Math.min(visible, s.getBoundingClientRect().right + 1);
    const out = [...t.rows].filter(row => row.cells[k] && row.cells[k].getBoundingClientRect().right > visible);
    if (out.length)
      problems.push(`proof table "${name(t.tBodies[0] || t)}": ${out.length} verdicts outside the column`);
  }
  for (const m of document.querySelectorAll('mjx-merror, [data-mjx-error]'))
    problems.push(`MathJax error: ${m.getAttribute('data-mjx-error') || m.textContent}`);
  const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
  const control = /[\u0000-\u0008\u000B\u000C\u000E-\u001F\u007F-\u009F]/;
  for (let n = walker.nextNode(); n; n = walker.nextNode()) {
    const p = n.parentElement;
    if (p && p.closest('script, style')) continue;
    // a tab in the indentation between tags is no text; one in a word, outside <pre>, is
    const tab = n.data.trim() && !(p && p.closest('pre')) ? n.data.trim().match(/\t/) : null;
    const c = n.data.match(control) || tab;
    if (c) {
      const code = c[0].charCodeAt(0).toString(16).padStart(4, '0');
      problems.push(`control character U+${code} in "${[...n.data.trim()].slice(0, 60).join('')}"`);
    }
  }
  if (dark) {
    const light = e => {
      for (let s = e; s; s = s.parentElement) {
        const m = css(s).backgroundColor.match(/[\d.]+/g).map(Number);
        if (m.length > 3 && m[3] === 0) continue;
        return 0.2126 * m[0] + 0.7152 * m[1] + 0.0722 * m[2] > 200;
      }
      return false;
    };
    for (const i of col.querySelectorAll('img'))
      if (i.getBoundingClientRect().width > 0 && !light(i))
        problems.push(`image on a dark backing in dark mode: ${[...(i.getAttribute('alt') || '')].slice(0, 60).join('')}`);
  }
  return problems;
}
