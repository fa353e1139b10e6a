# cli_NAME: cli/SCRIPT ANET [ARGS...] WORKDIR (the build's cli_NAME folder)
function(anet_script_test name script)
  add_test(NAME cli_${name}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/${script} $<TARGET_FILE:anet> ${ARGN}
            ${CMAKE_CURRENT_BINARY_DIR}/cli_${name})
endfunction()

# cli_NAME: cli/SCRIPT ANET TOOL WORKDIR, for a check that needs TOOL (a
# program the install script brings under --test); without it, a warning
# at configure time says the test is not built and what installs it.
function(anet_tool_test name script tool have what)
  if(have AND tool)
    anet_script_test(${name} ${script} ${tool})
  else()
    message(WARNING "anet: no ${what}: the test cli_${name} is not built "
                    "(scripts/install-deps.sh --test installs it)")
  endif()
endfunction()

# Command-line behaviour: help, version, info figures, exit codes of bad
# input, numerical failure and I/O failure, reproducibility.
anet_cli_test(version 0 "^anet [0-9]+\\.[0-9]+\\.[0-9]+" --version)
anet_cli_test(help 0 "usage: anet COMMAND" --help)
anet_cli_test(help_run 0 "usage: anet run" help run)
anet_cli_test(help_compare 0 "usage: anet compare .*one-pixel displacement rule.*--pixelmatch .*--blend white\\|checkerboard"
  help compare)
anet_cli_test(help_scene 0 "activity" help scene)
anet_cli_test(unknown_command 2 "unknown command 'frobnicate'" frobnicate)
anet_cli_test(unknown_option 2 "unknown option '--frob'" run --frob)
anet_cli_test(two_scenes 2 "more than one scene" info tiny.scene tiny.scene)
anet_cli_test(missing_scene 4 "no_such.scene: cannot read" info no_such.scene)
# 50 x 50: 50 x 49 horizontal bonds and 49 x 99 to the next rows, 7301;
# mean coordination 2 x 7301 / 2500
anet_cli_test(info_default 0 "nodes: 2500.*bonds: 7301.*mean_coordination: 5.8408" info)
# the figures that follow from theory: the lattice's stiffness bound 6,
# the explicit limits 2 / lambda_max and 2.7853 / lambda_max, phi
anet_script_test(info_fields info_check.sh)
anet_cli_test(info_set 0 "nodes: 144.*steps: 2000" info --set network.rows=12 --set network.cols=12
  "--set=protocol.[0].time=20.0")
# a dt beyond the predicted limit: refused, naming it; run anyway when allowed,
# it fails at run time with exit 3; rkc has no such limit
anet_cli_test(unstable_refused 2
  "tiny.scene: dynamics.dt = 1 exceeds the stability limit of heun, 2 / lambda_max = 0.149[0-9]* .*use dt <= 0.149.*dynamics.allow_unstable = true"
  run tiny.scene -o ${CMAKE_CURRENT_BINARY_DIR}/cli_refused --quiet --set dynamics.dt=1.0)
anet_cli_test(unstable_run 3 "numerical failure at t = .*dt_max|numerical failure at t = .*stability"
  run tiny.scene -o ${CMAKE_CURRENT_BINARY_DIR}/cli_unstable --quiet --set dynamics.dt=1.0
  --set dynamics.allow_unstable=true)
# the study's recipe on a collapsing core with the bare law: bounded chatter
# is a warning, the run ends with exit 0; extensile links at dt = 0.3 blow
# the sheet up: exit 3 with the time and step
anet_cli_test(chatter_warns 0
  "warning: bounded chatter: from t = [0-9.]+ \\(step [0-9]+\\), up to [0-9]+ ON active links.*amplitude of about f dt = 0.03 b.*the run went on"
  run tiny.scene -o ${CMAKE_CURRENT_BINARY_DIR}/cli_chatter --quiet --set activity.cutoff=0
  --set activity.force=3.0 "--set=protocol.[0].time=30.0")
anet_cli_test(blowup_stops 3 "numerical (failure|blow-up) at t = [0-9.]+ \\(step [0-9]+\\)"
  run tiny.scene -o ${CMAKE_CURRENT_BINARY_DIR}/cli_blowup --quiet --set activity.force=-6.0
  --set dynamics.dt=0.3 "--set=protocol.[0].time=300.0")
# anet info predicts the fold: 6 + 10 f^1.08 / ls^0.74 = 641.6 at f = 6,
# ls = 0.05, heun's limit 2 / 641.6 = 0.003117 below dt = 0.01
anet_cli_test(info_collapse 0
  "collapse: f_max = 6 > K b - cutoff = 0.95: .* L\\* = 0.0129 b.*lambda_max_folded: 641.6 .*dt_max_heun_folded: 0.003117 \\(dt beyond.*folded: heun at dt = 0.01 chatters.*amplitude of about f dt = 0.06 b.*rkc_stages_folded: about [0-9]+"
  info tiny.scene --set activity.force=6.0 --set activity.cutoff=0.05)
anet_cli_test(info_no_collapse 0 "dt_max_rk4: [0-9.]+ force_values"
  info tiny.scene --set activity.force=0.5 --set activity.cutoff=0.05)
anet_cli_test(relax_needs_mean_field 2
  "dynamics.method: \"relax\" descends to the minimum of a fixed energy: it needs activity.switching = \"mean-field\" or \"frozen\""
  info tiny.scene "--set=dynamics.method=\"relax\"")
# auto: heun where the sheet does not fold (f = 0.8 < K b - cutoff), rkc
# where it folds below the default soft length (f = 2) or with the bare law
anet_cli_test(auto_says_why 0
  "method: heun method_auto: picked heun at dt = 0.01 because switching \"telegraph\" switches the links on the dt grid.*within 0.95 of its limit"
  info tiny.scene "--set=dynamics.method=\"auto\"" --set activity.force=0.8)
anet_cli_test(auto_fold_rkc 0
  "method: rkc method_auto: picked rkc at dt = 0.01 because .*beyond 0.95 of heun's limit 0.0031.*once bonds fold to the soft length 0.01.*where heun's collapsed bonds would chatter.*about [0-9]+ a step once folded"
  info tiny.scene "--set=dynamics.method=\"auto\"")
anet_cli_test(auto_bare_law_rkc 0
  "note: dynamics.method = \"auto\" picked rkc at dt = 0.01: .*beyond 0.95 of heun's limit"
  run tiny.scene -o ${CMAKE_CURRENT_BINARY_DIR}/cli_auto "--set=dynamics.method=\"auto\""
  --set activity.cutoff=1e-9 "--set=protocol.[0].average_from=1.0" "--set=protocol.[0].time=2.0")
# rkc far beyond the explicit limit: stable, and near a fine rk4 run
anet_script_test(rkc_large_dt rkc_check.sh)
anet_cli_test(unwritable_output 4 "cannot create"
  run tiny.scene -o /proc/anet-cannot-write --quiet)
anet_cli_test(state_after_end 2 "outputs.state.at: time 500 is after the end"
  run tiny.scene -o ${CMAKE_CURRENT_BINARY_DIR}/cli_late --quiet "--set=outputs.state.at=(500.0)")
anet_cli_test(odd_movie_note 0 "note: outputs.movie: 1281 x 721 rounded down to 1280 x 720"
  info --set outputs.movie.width=1281 --set outputs.movie.height=721)
anet_cli_test(missing_font 4
  "nofont.scene:7: outputs.snapshot.\\[0\\].font: font '/no/such/font.ttf': cannot open: No such file"
  run nofont.scene -o ${CMAKE_CURRENT_BINARY_DIR}/cli_nofont --quiet)
add_test(NAME cli_accuracy_frozen
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/accuracy_check.sh $<TARGET_FILE:anet>
          ${CMAKE_CURRENT_BINARY_DIR}/cli_accuracy)
# The bare law (a soft length of 1e-9: stiffness f/L as ON bonds collapse)
# makes the reference too stiff for the budget; the default soft length
# does not (cli_accuracy_frozen and the docs' charts).
anet_cli_test(accuracy_stiff_reference 3
  "the reference \\(adaptive, tolerance 1e-11\\) did not reach T = 1 within 20000 force evaluations"
  accuracy tiny.scene -o ${CMAKE_CURRENT_BINARY_DIR}/cli_accuracy_stiff --time 1 --budget 20000
  --set activity.cutoff=1e-9)
# anet accuracy --steady: the steady-state error of every method, and the
# mean-field and quasi-static answers against the stochastic one
anet_script_test(accuracy_steady steady_check.sh)
anet_cli_test(help_accuracy 0 "usage: anet accuracy .*--steady.*--seeds N.*--average-from T0.*--forces"
  help accuracy)
anet_cli_test(accuracy_steady_one_seed 2
  "--seeds '1': a whole number of seeds, 2 to 31 .*a confidence interval needs N >= 2"
  accuracy tiny.scene --steady --seeds 1)
anet_cli_test(accuracy_steady_seeds_not_whole 2 "--seeds '2.5': a whole number of seeds"
  accuracy tiny.scene --steady --seeds 2.5)
anet_cli_test(accuracy_steady_too_many_seeds 2 "--seeds '32': a whole number of seeds, 2 to 31"
  accuracy tiny.scene --steady --seeds=32)
# one parser of number lists (cli/common.c) for accuracy and limits
anet_cli_test(accuracy_steady_bad_forces 2
  "--forces '0.5,,2': not a comma-separated list of numbers"
  accuracy tiny.scene --steady --forces 0.5,,2)
anet_cli_test(accuracy_steady_forces_not_numbers 2
  "--forces '1,two': not a comma-separated list of numbers"
  accuracy tiny.scene --steady --forces 1,two)
anet_cli_test(accuracy_steady_too_many_forces 2 "--forces '1,2,3,.*,33': at most 32 values"
  accuracy tiny.scene --steady --forces 1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20,21,22,23,24,25,26,27,28,29,30,31,32,33)
anet_cli_test(accuracy_steady_forces_missing 2 "--forces needs a value"
  accuracy tiny.scene --steady --forces)
anet_cli_test(accuracy_steady_empty_window 2
  "--average-from 20: the averaging window \\[T0, T\\] is empty: T0 must be below the end T = 20 \\(--time"
  accuracy tiny.scene --steady --time 20 --average-from 20)
anet_cli_test(accuracy_steady_window_after_end 2 "--average-from 30: the averaging window"
  accuracy tiny.scene --steady --time 20 --average-from 30)
anet_cli_test(accuracy_steady_negative_window 2 "--average-from '-1': must be a time >= 0"
  accuracy tiny.scene --steady --average-from -1)
# a missing value is named whichever option it is (not "unknown option")
anet_cli_test(accuracy_time_needs_value 2 "--time needs a value" accuracy tiny.scene --time)
anet_cli_test(accuracy_budget_needs_value 2 "--budget needs a value" accuracy tiny.scene --budget)
anet_cli_test(accuracy_seeds_need_steady 2 "--seeds needs --steady"
  accuracy tiny.scene --seeds 3)
anet_cli_test(accuracy_steady_not_frozen 2 "--frozen and --steady exclude each other"
  accuracy tiny.scene --steady --frozen)
# anet limits: measured against predicted stability limits (limits_check.sh),
# and its usage errors, each naming the option
anet_script_test(limits limits_check.sh)
anet_cli_test(help_limits 0 "usage: anet limits .*--forces F1,F2" help limits)
anet_cli_test(limits_bad_forces 2 "--forces '1,x': not a comma-separated list of numbers"
  limits tiny.scene --forces 1,x)
anet_cli_test(limits_empty_force 2 "--forces '1,,2': not a comma-separated list of numbers"
  limits tiny.scene --forces 1,,2)
anet_cli_test(limits_forces_needs_value 2 "--forces needs a comma-separated list of numbers"
  limits tiny.scene --forces)
anet_cli_test(limits_repeated_force 2 "--forces '1,2,1': 1 appears twice"
  limits tiny.scene --forces=1,2,1)
anet_cli_test(limits_negative_time 2 "--times '0,-5': -5 is below 0"
  limits tiny.scene --times 0,-5)
anet_cli_test(limits_zero_steps 2 "--steps '0': must be a whole number of steps from 1 to 1000000"
  limits tiny.scene --steps 0)
anet_cli_test(limits_negative_steps 2 "--steps '-3': must be a whole number of steps"
  limits tiny.scene --steps -3)
anet_cli_test(limits_fractional_steps 2 "--steps '2.5': must be a whole number of steps"
  limits tiny.scene --steps=2.5)
# the scene's own run at dt = 1 blows up on the way to T = 500: exit 3
anet_cli_test(limits_scene_unstable 3
  "the scene's own run \\(heun at dt = 1, f = 0\\) blew up before T = 500"
  limits tiny.scene -o ${CMAKE_CURRENT_BINARY_DIR}/cli_limits_unstable --forces 0 --times 0,500
  --steps 20 --set dynamics.dt=1.0)
anet_cli_test(limits_unknown_option 2 "unknown option '--frob'" limits tiny.scene --frob)
anet_cli_test(gl_needs_value 2 "--gl needs a value" run tiny.scene --gl)
anet_cli_test(compare_to_needs_value 2 "--compare-to needs a value" run tiny.scene --compare-to)
# `anet help` lists every option the parsers take, each command's help
# explains its own, and the study commands refuse a run's options
add_test(NAME cli_help_complete
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/help_check.sh $<TARGET_FILE:anet>
          ${PROJECT_SOURCE_DIR}/src)
# the closing line says what the pictures took of the run (timing_line_check.sh)
anet_script_test(timing_line timing_line_check.sh)
add_test(NAME cli_reproducible
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/repro.sh $<TARGET_FILE:anet>
          ${CMAKE_CURRENT_BINARY_DIR}/cli_repro
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_scenes.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_scenes.cmake)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/scene_files.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/cli/scene_files.cmake)
endif()
# The speed-up validation script, in miniature (docs/methods.md).
add_test(NAME cli_speedup_sweep_quick
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/speedup_check.sh $<TARGET_FILE:anet>
          ${CMAKE_CURRENT_BINARY_DIR}/cli_speedup)
# anet sweep: runs against single runs, the ensemble against awk, --jobs 1
# against --jobs 2, a kill and a resume, bad input (sweep_check.sh)
anet_script_test(sweep sweep_check.sh)
anet_cli_test(help_sweep 0 "usage: anet sweep .*--vary KEY=VALUES.*--samples N.*--jobs N"
  help sweep)
anet_cli_test(sweep_bad_samples 2 "--samples '0': a whole number, 1 to 100000"
  sweep tiny.scene --samples 0)
anet_cli_test(sweep_bad_jobs 2 "--jobs 'two': a whole number, 1 to 4096"
  sweep tiny.scene --jobs two)
anet_cli_test(sweep_vary_needs_value 2 "--vary needs a value" sweep tiny.scene --vary)
# anet sweep under mpirun (built with OpenMPI: scripts/install-deps.sh --test
# installs it, so CI always runs this)
find_program(ANET_MPIRUN NAMES mpirun mpiexec)
anet_tool_test(sweep_mpi sweep_mpi_check.sh "${ANET_MPIRUN}" "${MPI_C_FOUND}" "OpenMPI")
anet_tool_test(figure_mpi figure_mpi_check.sh "${ANET_MPIRUN}" "${MPI_C_FOUND}" "OpenMPI")
# the study's scenes carry their sweeps: quick versions of two of them
anet_cli_test(sweep_scene_defects 0 "4 points x 2 samples = 8 runs.*wrote .*ensemble.csv"
  sweep ${PROJECT_SOURCE_DIR}/scenes/defects_core.scene -o ${CMAKE_CURRENT_BINARY_DIR}/cli_sweep_defects
  --set network.rows=12 --set network.cols=12 --set "protocol.[0].time=20.0"
  --set "protocol.[0].average_from=18.0" --samples 2 --jobs 2)
anet_cli_test(sweep_scene_core 0 "3 points x 1 sample = 3 runs.*wrote .*ensemble.csv"
  sweep ${PROJECT_SOURCE_DIR}/scenes/sweep_core.scene -o ${CMAKE_CURRENT_BINARY_DIR}/cli_sweep_core
  --set network.rows=12 --set network.cols=12 --set "protocol.[0].time=20.0"
  --set "protocol.[0].average_from=18.0" --vary "protocol.[0].force=0.5,1,3" --samples 1)
# each starts from an empty folder (a changed scene is another sweep)
foreach(t defects core)
  add_test(NAME cli_sweep_scene_${t}_clean
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${CMAKE_CURRENT_BINARY_DIR}/cli_sweep_${t})
  set_tests_properties(cli_sweep_scene_${t}_clean PROPERTIES FIXTURES_SETUP sweep_scene_${t})
  set_tests_properties(cli_sweep_scene_${t} PROPERTIES FIXTURES_REQUIRED sweep_scene_${t})
endforeach()
# faults and bad input tried on purpose (issue 13): each a clear error
anet_cli_test(steps_overflow 2
  "protocol.\\[0\\].time: time 1e17 at dt = 0.01 is 1e\\+19 steps per force value: at most 1e\\+12"
  info tiny.scene "--set=protocol.[0].time=1e17")
anet_cli_test(dt_underflow 2 "dynamics.dt: time 20 at dt = 1e-320 is inf steps per force value"
  info tiny.scene --set dynamics.dt=1e-320)
anet_cli_test(jitter_too_large 2 "network.jitter: 1e308 is out of range: must be in \\[0, 1000\\]"
  info tiny.scene --set network.jitter=1e308)
anet_cli_test(scene_not_a_file 2 "/dev/zero: larger than 16 MiB: not a scene file" info /dev/zero)
add_test(NAME cli_output_full
  COMMAND sh -c "\"$0\" info \"$1\" > /dev/full 2> /dev/null; [ $? = 4 ] && \"$0\" compare \"$2\" \"$2\" > /dev/full 2> /dev/null; [ $? = 2 ]"
          $<TARGET_FILE:anet> ${CMAKE_CURRENT_SOURCE_DIR}/cli/tiny.scene
          ${CMAKE_CURRENT_SOURCE_DIR}/golden/expected/links.png)
# --diff onto an input is refused and the input stays as it was (on a copy)
add_test(NAME cli_diff_onto_input
  COMMAND sh -c "cp \"$1\" \"$2\" && \"$0\" compare \"$2\" \"$1\" --diff \"$2\" 2>&1 | grep -q 'is the expected image' && cmp -s \"$1\" \"$2\""
          $<TARGET_FILE:anet> ${CMAKE_CURRENT_SOURCE_DIR}/golden/expected/links.png
          ${CMAKE_CURRENT_BINARY_DIR}/cli_diff_onto_input.png)
# anet run stopped by SIGINT, SIGTERM, and two signals (interrupt_check.sh;
# ffprobe comes with scripts/install-deps.sh --test)
find_program(ANET_FFPROBE ffprobe)
anet_tool_test(interrupt interrupt_check.sh "${ANET_FFPROBE}" TRUE "ffprobe (ffmpeg)")
# The trajectories read with the field's own readers, under Debian's
# python3 (/usr/bin: the python3-ase and python3-h5py packages are its;
# scripts/install-deps.sh --test installs them). cli_NAME runs SCRIPT ANET
# WORKDIR when the python imports MODULES; without them configuring warns.
find_program(ANET_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
function(anet_python_test name script modules package)
  set(missing 1)
  if(ANET_DEBIAN_PYTHON)
    execute_process(COMMAND ${ANET_DEBIAN_PYTHON} -c "import ${modules}"
                    RESULT_VARIABLE missing OUTPUT_QUIET ERROR_QUIET)
  endif()
  if(missing EQUAL 0)
    add_test(NAME cli_${name}
      COMMAND ${ANET_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/${script}
              $<TARGET_FILE:anet> ${CMAKE_CURRENT_BINARY_DIR}/cli_${name})
  else()
    message(WARNING "anet: no python3 with ${package}: the test cli_${name} is not built "
                    "(scripts/install-deps.sh --test installs it)")
  endif()
endfunction()
# bond counts of diluted sheets derived from the lattice and the dilution
# stream's draws (dilution_check.py), not copied from anet's output
anet_python_test(dilution_counts dilution_check.py "re" "python3")
# extended XYZ read by ASE
anet_python_test(trajectory_ase trajectory_check.py "ase.io" "python3-ase")
find_program(ANET_FFMPEG ffmpeg)
# anet render: a run's pictures drawn again from its trajectory, the same
# bytes and frames (render_check.sh; ffmpeg decodes the movies)
anet_tool_test(render render_check.sh "${ANET_FFMPEG}" TRUE "ffmpeg")
# H5MD read by h5py
anet_python_test(trajectory_h5md trajectory_h5md_check.py "h5py, numpy" "python3-h5py")
# anet compare --pixelmatch counts what pixelmatch 7 counts: against an
# independent implementation of its published algorithm on fixtures built
# by the script (pixelmatch_check.py, pixelmatch_ref.py; numpy)
anet_python_test(pixelmatch pixelmatch_check.py "numpy" "python3-numpy")
# ... and against the counts pixelmatch's own test suite publishes for its
# fixtures, which this repository does not hold: give a copy of
# pixelmatch 7.2.0's test/fixtures folder (pixelmatch_published.py)
set(ANET_PIXELMATCH_FIXTURES "" CACHE PATH
    "a copy of pixelmatch 7.2.0's test/fixtures: adds the test cli_pixelmatch_published")
if(ANET_PIXELMATCH_FIXTURES AND ANET_DEBIAN_PYTHON)
  add_test(NAME cli_pixelmatch_published
    COMMAND ${ANET_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/pixelmatch_published.py
            $<TARGET_FILE:anet> ${CMAKE_CURRENT_BINARY_DIR}/cli_pixelmatch_published
            ${ANET_PIXELMATCH_FIXTURES})
endif()
# movie runs stopped at random moments (SIGINT, kill -9) and resumed: every
# CSV byte for byte, every frame once (resume_check.sh; ffmpeg decodes)
anet_tool_test(resume resume_check.sh "${ANET_FFMPEG}" TRUE "ffmpeg")
# the default movie settings keep the study's fidelity: 120 frames of Mov1
# within 45 dB (luma PSNR) of the lossless movie (movie_fidelity_check.sh,
# docs/movies.md "Presets and crf"; ffmpeg's psnr filter)
anet_tool_test(movie_fidelity movie_fidelity_check.sh "${ANET_FFMPEG}" TRUE "ffmpeg")
# a file size limit (ulimit -f: EFBIG, SIGXFSZ ignored): exit 4, the CSV cut
# back to its last whole row, no temporary left
add_test(NAME cli_file_size_limit
  COMMAND sh -c "rm -rf \"$2\"; (ulimit -f 16; \"$0\" run \"$1\" -o \"$2\" --quiet --set outputs.observables.every=0.01 2> \"$2.err\"); [ $? = 4 ] && grep -q 'cannot write: File too large (the file ends on its last whole row)' \"$2.err\" && [ \"$(tail -c 1 \"$2/observables.csv\" | od -An -c | tr -d ' ')\" = '\\n' ] && ! ls \"$2\" | grep -q tmp-"
          $<TARGET_FILE:anet> ${CMAKE_CURRENT_SOURCE_DIR}/cli/tiny.scene ${CMAKE_CURRENT_BINARY_DIR}/cli_fsize)
# what the fuzz targets found (tests/fuzz/regressions): a 14 kB PNG whose
# tEXt claims 2 GB (libpng allocated it: 2.1 GB, 3.5 s) is refused at once;
# a scene with a broken string is a syntax error naming its line
anet_cli_test(fuzz_png_huge_text 2 "a chunk of 2130706617 bytes, beyond the 67108864 anet reads"
  compare ../fuzz/regressions/png_huge_text.png ../fuzz/regressions/png_huge_text.png)
anet_cli_test(fuzz_scene_broken_string 2 "scene_broken_string.scene:29: syntax error"
  info ../fuzz/regressions/scene_broken_string.scene)
# a syntax error inside groups nested deeper than the key path's 16 levels
# (fuzz_scene read past the names kept: fixed), the key named to the 16th
anet_cli_test(fuzz_scene_deep_groups 2 "scene_deep_groups.scene:6: protocol.*: syntax error"
  info ../fuzz/regressions/scene_deep_groups.scene)
find_program(ANET_CLANG clang)
if(NOT ANET_SANITIZED) # the sanitized build (tests/sanitizers.sh) has its own fuzzing build
  anet_tool_test(fuzz_short fuzz_short.sh "${ANET_CLANG}" TRUE "clang (libFuzzer)")
endif()
if(TEST cli_fuzz_short)
  # one core for its 2 to 3 minutes (the three fuzzers run one after the
  # other, a fixed number of inputs each: nothing in it is timed): it starts
  # first (COST) and runs beside the other tests rather than alone at the end
  set_tests_properties(cli_fuzz_short PROPERTIES TIMEOUT 900 COST 100000
                       ENVIRONMENT ANET_OSMESA=${ANET_OSMESA})
endif()

# anet figure: the quick version of every figure of the study, its files,
# its CSV's shape and the physics that is cheap to assert, against the
# test's own computation (figure_check.sh, figure_check.py); bad input
foreach(group steady phi loops pictures samples movies switching)
  anet_script_test(figure_${group} figure_check.sh ${group})
endforeach()
anet_cli_test(figure_unknown 2 "figure: no figure '2' \\(anet figure --list\\)" figure 2)
anet_cli_test(figure_none 2 "figure: which figure\\? \\(anet figure --list names them\\)" figure)
anet_cli_test(figure_two 2 "figure: one figure at a time \\('1', then '3a'\\)" figure 1 3a)
anet_cli_test(figure_bad_jobs 2 "--jobs '0': a whole number, 1 to 4096" figure 1 --jobs 0)
anet_cli_test(figure_bad_option 2 "figure: unknown option '--fast'" figure 1 --fast)
anet_cli_test(figure_list 0 "  1     the four patterns.*  3a    steady Rg.*  6     hysteresis.*  mov2 "
  figure --list)
anet_cli_test(help_figure 0 "usage: anet figure ID[|]all .*--quick.*--scenes DIR.*--plan" help figure)
# a run's files, byte for byte, on 1, 2 and 3 threads and resumed on another
# count; bench's own bit check; info's threads and memory; bad values
anet_script_test(threads threads_check.sh)
# bench --render on a small sheet: the links drawn (auto draws them at
# 15 pixels per b) and the triangles, compared
anet_cli_test(bench_render 0
  "auto draws links.*links_fps: [0-9.]+.*fine_fps: [0-9.]+.*auto_fps: [0-9.]+ .*\"auto\" draws links here.*blocks_fine: "
  bench --render --rows 40 --cols 40 --steps 10 --frames 1)
anet_cli_test(bench_render_bad_frames 2 "--frames" bench --render --frames 0)
