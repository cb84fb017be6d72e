# The design report as a person sees it: written by `ambc report --html`,
# opened in headless Chromium, screenshotted, and every figure checked:
#  * it drew something (an <svg> with a non-empty box and content inside);
#  * curves that lie on top of each other (half or more of one within 2 px
#    of the other) differ in dash pattern or marker, so both stay visible;
#  * each axis carries one quantity with one unit ("label [unit]"), every
#    series of the figure is in that unit, and the label is what is drawn;
#  * a plot is at least 70 % of the page's column wide (issue 24: 500 px on
#    a page of 1100 px columns and some 9000 px length).
# The checker is first run on tests/html/bad_figures.html, which breaks each
# rule once, and must find every break there: a checker that finds nothing
# proves nothing.
file(REMOVE_RECURSE ${WORK_DIR})
find_program(CHROMIUM NAMES chromium chromium-browser REQUIRED)
set(checker "<script>
window.addEventListener('load', () => {
  const figures = [...document.querySelectorAll('figure')];
  const drawn = figures.filter(f => {
    const svg = f.querySelector('svg');
    if (!svg) return false;
    const box = svg.getBoundingClientRect();
    const content = svg.getBBox();
    return box.width > 50 && box.height > 50 && content.width > 10 && content.height > 10;
  });
  const problems = [];
  const name = (f, i) => (f.querySelector('figcaption') || {textContent: 'figure ' + i}).textContent.slice(0, 60);
  // The polylines of each gnuplot series, without the key's sample line.
  const series = svg => [...svg.querySelectorAll('g[id^=gnuplot_plot_]')].map(g => {
    const lines = [];
    let dash = '';
    for (const p of g.querySelectorAll('path')) {
      dash = dash || (p.getAttribute('stroke-dasharray') || '').trim();
      for (const sub of (p.getAttribute('d') || '').split('M')) {
        const n = sub.replace(/[LZz]/g, ' ').trim().split(/[ ,]+/).filter(x => x.length).map(Number);
        const poly = [];
        for (let i = 0; i + 1 < n.length; i += 2) poly.push([n[i], n[i + 1]]);
        if (poly.length < 2 || (poly.length == 2 && Math.abs(poly[0][1] - poly[1][1]) < 1e-6)) continue;
        lines.push(poly);
      }
    }
    const marks = [...g.querySelectorAll('use')].map(u => u.getAttribute('xlink:href') || u.getAttribute('href'));
    return {title: (g.querySelector('title') || {textContent: ''}).textContent, lines, dash,
            marker: [...new Set(marks)].sort().join(',')};
  });
  const distance = (p, a, b) => {
    const dx = b[0] - a[0], dy = b[1] - a[1], l = dx * dx + dy * dy;
    const t = l > 0 ? Math.max(0, Math.min(1, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l)) : 0;
    return Math.hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy);
  };
  const covered = (s, t) => {
    let near = 0, all = 0;
    for (const poly of s.lines) for (const p of poly) {
      ++all;
      let best = Infinity;
      for (const q of t.lines) for (let i = 0; i + 1 < q.length; ++i) best = Math.min(best, distance(p, q[i], q[i + 1]));
      if (best < 2) ++near;
    }
    return all > 0 ? near / all : 0;
  };
  figures.forEach((f, i) => {
    const svg = f.querySelector('svg');
    if (!svg) return;
    const s = series(svg);
    for (let a = 0; a < s.length; ++a) for (let b = a + 1; b < s.length; ++b) {
      if (Math.max(covered(s[a], s[b]), covered(s[b], s[a])) < 0.5) continue;
      if (s[a].dash == s[b].dash && s[a].marker == s[b].marker)
        problems.push('coinciding curves in one style: ' + s[a].title + ' / ' + s[b].title + ' in ' + name(f, i));
    }
    if (f.dataset.yLabel === undefined) return;  // a drawing, not a plot
    const width = Math.round(svg.getBoundingClientRect().width), column = document.body.clientWidth;
    if (width < 0.7 * column) problems.push('a plot ' + width + ' px wide in a ' + column + ' px column in ' + name(f, i));
    const text = svg.textContent;
    for (const [axis, label] of [['x', f.dataset.xLabel], ['y', f.dataset.yLabel]]) {
      if (!label) continue;
      const units = label.match(/\\[[^\\]]*\\]/g) || [];
      if (units.length != 1 || /[,;]|\\band\\b/.test(units[0])) problems.push(axis + ' axis (' + label + ') has not one unit in ' + name(f, i));
      if (!text.includes(label)) problems.push(axis + ' axis label (' + label + ') is not what is drawn in ' + name(f, i));
      if (axis == 'y' && units.length == 1) {
        const unit = units[0].slice(1, -1);
        for (const u of (f.dataset.seriesUnits || '').split('|'))
          if (u != unit) problems.push('a series in ' + u + ' on an axis in ' + unit + ' in ' + name(f, i));
      }
    }
  });
  document.body.setAttribute('data-figures', drawn.length + ' of ' + figures.length);
  document.body.setAttribute('data-problems', problems.length ? problems.join(' | ') : 'none');
});
</script>")
set(flags --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
          --disable-component-update --disable-sync --window-size=1200,2400 --virtual-time-budget=5000)

# Loads `page` with the checker, sets figures_drawn, figures_total and problems in the caller.
function(check_page page tag)
  file(READ ${page} html)
  string(REPLACE "</body>" "${checker}</body>" html "${html}")
  set(checked ${WORK_DIR}/${tag}-checked.html)
  file(WRITE ${checked} "${html}")
  execute_process(COMMAND ${CHROMIUM} ${flags} --user-data-dir=${WORK_DIR}/profile-${tag} --dump-dom file://${checked}
                  OUTPUT_VARIABLE dom ERROR_QUIET RESULT_VARIABLE rc TIMEOUT 120)
  string(REGEX MATCH "data-figures=\"([0-9]+) of ([0-9]+)\"" found "${dom}")
  if(NOT found)
    message(FATAL_ERROR "${tag}: Chromium did not run the figure check (rc ${rc})")
  endif()
  set(figures_drawn ${CMAKE_MATCH_1} PARENT_SCOPE)
  set(figures_total ${CMAKE_MATCH_2} PARENT_SCOPE)
  string(REGEX MATCH "data-problems=\"([^\"]*)\"" found "${dom}")
  set(problems "${CMAKE_MATCH_1}" PARENT_SCOPE)
endfunction()

# The checker against a page that breaks each rule once.
check_page(${SOURCE_DIR}/tests/html/bad_figures.html bad_figures)
foreach(expected "coinciding curves in one style: a / b" "y axis (force [N] and stiffness [N/m]) has not one unit"
                 "a series in N/m on an axis in N/V" "y axis label (|F| [N]) is not what is drawn" "a plot 300 px wide in a")
  string(FIND "${problems}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the figure checker missed \"${expected}\" in tests/html/bad_figures.html; it found: ${problems}")
  endif()
endforeach()
string(FIND "${problems}" "c / d" at)
if(NOT at EQUAL -1)
  message(FATAL_ERROR "the figure checker flagged curves that differ in dash pattern: ${problems}")
endif()

foreach(spec ${SPECS})
  execute_process(COMMAND ${AMBC} report ${SOURCE_DIR}/specs/${spec}.yaml --html ${WORK_DIR}/${spec}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "ambc report --html ${spec} failed: ${err}")
  endif()
  check_page(${WORK_DIR}/${spec}/index.html ${spec})
  if(NOT figures_drawn EQUAL figures_total OR figures_total EQUAL 0)
    message(FATAL_ERROR "${spec}: only ${figures_drawn} of ${figures_total} figures rendered")
  endif()
  if(NOT problems STREQUAL "none")
    message(FATAL_ERROR "${spec}: ${problems}")
  endif()
  execute_process(COMMAND ${CHROMIUM} ${flags} --user-data-dir=${WORK_DIR}/profile-${spec} --screenshot=${WORK_DIR}/${spec}/screenshot.png
                          file://${WORK_DIR}/${spec}/index.html
                  ERROR_QUIET OUTPUT_QUIET TIMEOUT 120)
  file(SIZE ${WORK_DIR}/${spec}/screenshot.png png_size)
  if(png_size LESS 20000)
    message(FATAL_ERROR "${spec}: screenshot is only ${png_size} bytes")
  endif()
  message(STATUS "${spec}: ${figures_total} figures rendered, curve styles and axis units checked, screenshot ${png_size} bytes")
endforeach()
