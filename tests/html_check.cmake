# The design report as a person sees it: written by `ambc report --html`,
# opened in headless Chromium, screenshotted, and every figure checked to have
# drawn something (an <svg> with a non-empty box and content inside).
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
  document.body.setAttribute('data-figures', drawn.length + ' of ' + figures.length);
});
</script>")
foreach(spec ${SPECS})
  execute_process(COMMAND ${AMBC} report ${SOURCE_DIR}/specs/${spec}.yaml --html ${WORK_DIR}/${spec}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "ambc report --html ${spec} failed: ${err}")
  endif()
  file(READ ${WORK_DIR}/${spec}/index.html page)
  string(REPLACE "</body>" "${checker}</body>" page "${page}")
  file(WRITE ${WORK_DIR}/${spec}/checked.html "${page}")
  set(flags --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
            --disable-component-update --disable-sync --user-data-dir=${WORK_DIR}/profile-${spec}
            --window-size=1200,2400 --virtual-time-budget=5000)
  execute_process(COMMAND ${CHROMIUM} ${flags} --dump-dom file://${WORK_DIR}/${spec}/checked.html
                  OUTPUT_VARIABLE dom ERROR_QUIET RESULT_VARIABLE rc TIMEOUT 120)
  string(REGEX MATCH "data-figures=\"([0-9]+) of ([0-9]+)\"" found "${dom}")
  if(NOT found)
    message(FATAL_ERROR "${spec}: Chromium did not run the figure check (rc ${rc})")
  endif()
  if(NOT CMAKE_MATCH_1 EQUAL CMAKE_MATCH_2 OR CMAKE_MATCH_2 EQUAL 0)
    message(FATAL_ERROR "${spec}: only ${CMAKE_MATCH_1} of ${CMAKE_MATCH_2} figures rendered")
  endif()
  execute_process(COMMAND ${CHROMIUM} ${flags} --screenshot=${WORK_DIR}/${spec}/screenshot.png
                          file://${WORK_DIR}/${spec}/index.html
                  ERROR_QUIET OUTPUT_QUIET TIMEOUT 120)
  file(SIZE ${WORK_DIR}/${spec}/screenshot.png png_size)
  if(png_size LESS 20000)
    message(FATAL_ERROR "${spec}: screenshot is only ${png_size} bytes")
  endif()
  message(STATUS "${spec}: ${CMAKE_MATCH_2} figures rendered, screenshot ${png_size} bytes")
endforeach()
