# The project's own snapshot tests (tests/golden/README.md): goldens checked
# with `anet run --compare-to`, proof that the check fails, determinism.
set(GOLDEN ${CMAKE_CURRENT_SOURCE_DIR}/golden)
set(GOLDEN_OUT ${CMAKE_CURRENT_BINARY_DIR}/golden)
anet_cli_test(golden_osmesa 0 "links.png +ok .*text.png +ok .*lattice.png +ok .*network.png +ok .*every image within the tolerance"
  run ${GOLDEN}/golden.scene -o ${GOLDEN_OUT}/osmesa --quiet --gl osmesa --compare-to ${GOLDEN}/expected)
anet_osmesa_tests(cli_golden_osmesa)
anet_cli_test(golden_tiny 0 "tiny.png +ok"
  run ${GOLDEN}/tiny.scene -o ${GOLDEN_OUT}/tiny --quiet --compare-to ${GOLDEN}/expected)
# one link recoloured (an ON active link, red) and the links moved by ~3 px: caught
anet_cli_test(golden_recoloured_link 1 "tiny.png +DIFFERENT .*differing pixels > 8.*--update-golden"
  run ${GOLDEN}/tiny.scene -o ${GOLDEN_OUT}/recoloured --quiet --compare-to ${GOLDEN}/expected
  --set activity.phi=0.1)
anet_cli_test(golden_moved_links 1 "tiny.png +DIFFERENT"
  run ${GOLDEN}/tiny.scene -o ${GOLDEN_OUT}/moved --quiet --compare-to ${GOLDEN}/expected
  --set network.jitter=0.02)
anet_cli_test(golden_missing 1 "tiny.png +NO GOLDEN .*run with --update-golden"
  run ${GOLDEN}/tiny.scene -o ${GOLDEN_OUT}/missing --quiet --compare-to ${GOLDEN_OUT}/no-goldens)
add_test(NAME golden_report_chromium
  COMMAND sh ${GOLDEN}/report_check.sh $<TARGET_FILE:anet> ${GOLDEN_OUT}/report)
add_test(NAME golden_threads_identical
  COMMAND sh ${GOLDEN}/threads_check.sh $<TARGET_FILE:anet> ${GOLDEN_OUT}/threads)

# anet compare: exit 0 same, 1 different (sizes too), 2 errors
set(GX ${GOLDEN}/expected)
anet_cli_test(compare_same 0 "differing pixels: 0 of 76800.*PSNR infinite.*result: same"
  compare ${GX}/links.png ${GX}/links.png)
anet_cli_test(compare_different 1 "result: DIFFERENT: [0-9]+ differing pixels > 8"
  compare ${GX}/links.png ${GX}/tiny.png)
anet_cli_test(compare_size 1 "result: SIZE: sizes differ: expected 320 x 240, actual 480 x 240"
  compare ${GX}/links.png ${GX}/text.png)
anet_cli_test(compare_json 1 "^\\{\"expected\": \".*links.png\", \"actual\": \".*tiny.png\", \"status\": \"different\", \"pass\": false.*\"diff_pixels\": [0-9]+.*\"tolerance\": \\{\"threshold\": 0.1"
  compare ${GX}/links.png ${GX}/tiny.png --json)
anet_cli_test(compare_tolerant 0 "result: same"
  compare ${GX}/links.png ${GX}/tiny.png --max-diff-pixels 100000 --max-diff-fraction 1 --min-psnr 0)
anet_cli_test(compare_missing 2 "no_such.png: cannot"
  compare ${GX}/links.png no_such.png)
anet_cli_test(compare_not_png 2 "tiny.scene.*not a PNG"
  compare ${GX}/links.png ${GOLDEN}/tiny.scene)
anet_cli_test(compare_bad_threshold 2 "--threshold 2: must be a number in \\[0, 1\\]"
  compare ${GX}/links.png ${GX}/links.png --threshold 2)
anet_cli_test(compare_one_file 2 "compare needs two images"
  compare ${GX}/links.png)
# pixelmatch's count (--pixelmatch; --blend: what semi-transparent pixels are seen over)
anet_cli_test(compare_pixelmatch 1 "counted with threshold 0.1, anti-aliasing detected by pixelmatch's rule differing pixels: [0-9]+ of 76800"
  compare ${GX}/links.png ${GX}/tiny.png --pixelmatch)
anet_cli_test(compare_pixelmatch_json 1 "\"tolerance\": \\{\"threshold\": 0.1, \"detect_aa\": true, \"rule\": \"pixelmatch\", \"blend\": \"checkerboard\""
  compare ${GX}/links.png ${GX}/tiny.png --pixelmatch --blend=checkerboard --json)
anet_cli_test(compare_default_json 1 "\"rule\": \"anet\", \"blend\": \"white\""
  compare ${GX}/links.png ${GX}/tiny.png --json)
anet_cli_test(compare_bad_blend 2 "--blend grey: must be white or checkerboard"
  compare ${GX}/links.png ${GX}/links.png --blend grey)
anet_cli_test(compare_blend_needs_value 2 "--blend needs a value: white or checkerboard"
  compare ${GX}/links.png ${GX}/links.png --blend)
anet_cli_test(golden_tiny_pixelmatch 0 "threshold 0.1, anti-aliasing detected by pixelmatch's rule, semi-transparent pixels over a checkerboard; .*tiny.png +ok"
  run ${GOLDEN}/tiny.scene -o ${GOLDEN_OUT}/tiny-pixelmatch --quiet --compare-to ${GOLDEN}/expected
  --pixelmatch --blend checkerboard)
add_test(NAME golden_compare_files
  COMMAND sh ${GOLDEN}/compare_check.sh $<TARGET_FILE:anet> ${GOLDEN_OUT}/compare)

# Another CPU: the portable force kernel (what a machine without AVX-512
# runs) gives the goldens, and so do the --deterministic llvmpipe settings.
anet_cli_test(golden_portable_kernel 0 "every image within the tolerance"
  run ${GOLDEN}/golden.scene -o ${GOLDEN_OUT}/portable --quiet --compare-to ${GOLDEN}/expected)
set_tests_properties(cli_golden_portable_kernel PROPERTIES ENVIRONMENT ANET_KERNEL=portable)
anet_cli_test(golden_deterministic 0 "every image within the tolerance"
  run ${GOLDEN}/golden.scene -o ${GOLDEN_OUT}/deterministic --quiet --deterministic
  --compare-to ${GOLDEN}/expected)
# Another rasterizer: Mesa's softpipe (no MSAA, its own edge rules) stands in
# for another Mesa version: within the default tolerance too.
anet_cli_test(golden_softpipe 0 "every image within the tolerance"
  run ${GOLDEN}/golden.scene -o ${GOLDEN_OUT}/softpipe --quiet --compare-to ${GOLDEN}/expected)
set_tests_properties(cli_golden_softpipe PROPERTIES ENVIRONMENT GALLIUM_DRIVER=softpipe)
# The EGL (surfaceless) backend: the same goldens, within the default tolerance.
anet_cli_test(golden_egl 0 "links.png +ok .*text.png +ok .*lattice.png +ok .*network.png +ok .*every image within the tolerance"
  run ${GOLDEN}/golden.scene -o ${GOLDEN_OUT}/egl --quiet --gl egl --compare-to ${GOLDEN}/expected)
if(ANET_HAVE_OSMESA)
  set(known "osmesa, egl")
else()
  set(known "egl")
endif()
anet_cli_test(gl_unknown 2 "--gl: unknown GL backend 'vulkan' \\(known: ${known}\\)"
  run ${GOLDEN}/tiny.scene -o ${GOLDEN_OUT}/unknown --quiet --gl vulkan)
# The backends this build has, in anet --version and the help (the default
# first). In a build without OSMesa, --gl osmesa (anet run, anet render) is
# bad input that says so, why and how to get it; a build with OSMesa has no
# such case, so these two exist only in a build without it (the EGL-only
# pass of CI, tests/egl_only.sh).
if(ANET_HAVE_OSMESA)
  anet_cli_test(version_backends 0 "^anet [0-9.]+ GL backends \\(--gl\\) of this build: osmesa \\(the default\\), egl *$"
    --version)
  anet_cli_test(help_backends 0 "GL backends \\(--gl\\) of this build: osmesa \\(the default\\), egl" help run)
else()
  string(REGEX REPLACE "([][()+*.^$?|\\])" "\\\\\\1" why "${ANET_OSMESA_ABSENT}")
  anet_cli_test(version_backends 0 "^anet [0-9.]+ GL backends \\(--gl\\) of this build: egl \\(the default\\) no osmesa: ${why};"
    --version)
  anet_cli_test(help_backends 0 "GL backends \\(--gl\\) of this build: egl \\(the default\\) no osmesa: ${why};" help run)
  set(no_osmesa "GL backend 'osmesa': this build of anet has no OSMesa \\(${why}\\); use egl.*-DANET_OSMESA=ON.*libosmesa6-dev")
  anet_cli_test(gl_no_osmesa 2 "^anet: --gl: ${no_osmesa}"
    run ${GOLDEN}/tiny.scene -o ${GOLDEN_OUT}/no_osmesa --quiet --gl osmesa)
  anet_cli_test(render_gl_no_osmesa 2 "^anet: --gl: ${no_osmesa}"
    render ${GOLDEN_OUT}/no_osmesa/trajectory.xyz --gl osmesa)
endif()
# exact: under --deterministic every golden is drawn again pixel for pixel
# (threshold 0, anti-aliasing counted, no differing pixel allowed), on the
# Mesa this suite runs with (docs/ci.md, "Exact goldens")
anet_cli_test(golden_exact 0 "threshold 0, anti-aliasing counted.*links.png +ok +0 .*text.png +ok +0 .*lattice.png +ok +0 .*network.png +ok +0 .*every image within the tolerance"
  run ${GOLDEN}/golden.scene -o ${GOLDEN_OUT}/exact --quiet --deterministic
  --compare-to ${GOLDEN}/expected --threshold 0 --no-aa --max-diff-pixels 0)
