# The ready scenes of scenes/ (docs/scenes.md, "Ready scenes"): every one is
# a valid 50 x 50 scene, the study's figures show in `anet info`, a few run
# for real on a small sheet for a short time, and Mov1 is the default scene.
# Tests run from tests/cli, so the scenes are at ../../scenes.
file(GLOB anet_ready_scenes CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/*.scene)
list(SORT anet_ready_scenes)
foreach(path IN LISTS anet_ready_scenes)
  get_filename_component(name ${path} NAME_WE)
  anet_cli_test(scene_${name} 0 "nodes: 2500" info ../../scenes/${name}.scene)
endforeach()
# the figures' own scenes (scenes/study/, anet figure): valid 50 x 50 scenes
# whose step counts are what their comments say
file(GLOB anet_study_scenes CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/study/*.scene)
foreach(path IN LISTS anet_study_scenes)
  get_filename_component(name ${path} NAME_WLE)
  anet_cli_test(scene_study_${name} 0 "nodes: 2500" info ../../scenes/study/${name}.scene)
endforeach()
anet_cli_test(scene_study_hysteresis_uniform_0.9_steps 0 "force_values: 46 .*steps: 196000000"
  info ../../scenes/study/hysteresis_uniform_0.9.scene)
anet_cli_test(scene_study_hysteresis_uniform_0.8_steps 0 "force_values: 41 .*steps: 146000000"
  info ../../scenes/study/hysteresis_uniform_0.8.scene)

# The study's protocols, as `anet info` counts them (20 us/step estimates in
# the scenes' comments are based on these step counts).
anet_cli_test(scene_mov1_active_core_figures 0
  "pattern: core.*phi: 0\\.204493.*method: heun.*dt: 0\\.01.*force_values: 1 steps: 200000 "
  info ../../scenes/mov1_active_core.scene)
anet_cli_test(scene_mov2_active_periphery_figures 0
  "pattern: periphery.*phi_target: 0\\.195.*force: 3 .*force_values: 1 steps: 200000 "
  info ../../scenes/mov2_active_periphery.scene)
foreach(pattern uniform core periphery patches)
  anet_cli_test(scene_sweep_${pattern}_figures 0
    "pattern: ${pattern}.*force_max: 6 .*force_values: 11 steps: 22000000 "
    info ../../scenes/sweep_${pattern}.scene)
  anet_cli_test(scene_relaxation_${pattern}_figures 0
    "pattern: ${pattern}.*force_values: 1 steps: 2000000 .*observables.csv: .* every 1 \\(20001 rows\\)"
    info ../../scenes/relaxation_${pattern}.scene)
endforeach()
foreach(pattern uniform core)
  anet_cli_test(scene_hysteresis_${pattern}_figures 0
    "pattern: ${pattern}.*force_max: 1\\.2 .*force_values: 61 steps: 122000000 "
    info ../../scenes/hysteresis_${pattern}.scene)
endforeach()
anet_cli_test(scene_hysteresis_uniform_fmax_0.5 0 "force_values: 26 steps: 52000000 "
  info ../../scenes/hysteresis_uniform.scene "--set=protocol.[0].force.to=0.5"
  "--set=protocol.[1].force.from=0.5" "--set=protocol.[1].force.to=-0.5"
  "--set=protocol.[2].force.from=-0.5" "--set=protocol.[2].force.to=0.5")
# (its bond counts, keep 0.99 and seed 7, are derived by cli_dilution_counts)
anet_cli_test(scene_defects_core_figures 0
  "bonds: [0-9]+ bonds_intact: 7301 .*steps: 2000000 "
  info ../../scenes/defects_core.scene)
anet_cli_test(scene_switching_tau3_figures 0 "steps: 2000000 "
  info ../../scenes/switching_tau3.scene)

# Mov1 is the built-in default scene.
add_test(NAME cli_scene_mov1_is_default
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/same_info.sh $<TARGET_FILE:anet>
          ../../scenes/mov1_active_core.scene
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)

# Quick real runs: a 12 x 12 sheet for a short time (well under 2 s each).
set(anet_small --set network.rows=12 --set network.cols=12)
anet_cli_test(scene_mov1_active_core_quick 0 "anet: 2000 steps \\(t = 20\\)"
  run ../../scenes/mov1_active_core.scene -o ${CMAKE_CURRENT_BINARY_DIR}/scene_mov1_active_core
  ${anet_small} "--set=protocol.[0].time=20.0")
anet_cli_test(scene_sweep_core_quick 0 "anet: 2200 steps \\(t = 22\\)"
  run ../../scenes/sweep_core.scene -o ${CMAKE_CURRENT_BINARY_DIR}/scene_sweep_core
  ${anet_small} "--set=protocol.[0].time=2.0" "--set=protocol.[0].average_from=1.8")
anet_cli_test(scene_hysteresis_core_quick 0 "anet: 6100 steps \\(t = 61\\)"
  run ../../scenes/hysteresis_core.scene -o ${CMAKE_CURRENT_BINARY_DIR}/scene_hysteresis_core
  ${anet_small} "--set=protocol.[*].time=1.0" "--set=protocol.[*].average_from=0.9")
# the progress line names the force value and the stage (the last of 61:
# 1.2, closing the third stage)
anet_cli_test(scene_hysteresis_core_progress 0 "100\\.0%.*f = 1\\.2 +value 61/61, stage 3/3"
  run ../../scenes/hysteresis_core.scene -o ${CMAKE_CURRENT_BINARY_DIR}/scene_hysteresis_core_p
  ${anet_small} "--set=protocol.[*].time=1.0" "--set=protocol.[*].average_from=0.9")
# [*] sets every stage: 61 values of 1.0 at dt = 0.01; setting stage 0 alone
# (13 values: 0 .. 1.2) leaves stages 1 and 2 (24 values each) at 20000 time
# units a value, 2e6 steps: 48 x 2e6 = 96000000 of 1300 + 96000000, warned
anet_cli_test(scene_hysteresis_uniform_every_stage 0 "force_values: 61 steps: 6100 "
  info ../../scenes/hysteresis_uniform.scene
  "--set=protocol.[*].time=1.0" "--set=protocol.[*].average_from=0.9")
anet_cli_test(scene_hysteresis_uniform_some_stages 0
  "warning: --set changed the time of stage 0 only: stages 1, 2 keep the scene's times \\(96000000 of the run's 96001300 steps\\)"
  info ../../scenes/hysteresis_uniform.scene
  "--set=protocol.[0].time=1.0" "--set=protocol.[0].average_from=0.9")
anet_cli_test(scene_stochasticity_core_quick 0 "anet: 2000 steps \\(t = 20\\)"
  run ../../scenes/stochasticity_core.scene
  -o ${CMAKE_CURRENT_BINARY_DIR}/scene_stochasticity_core ${anet_small} --set activity.seed=2
  "--set=protocol.[0].time=20.0" "--set=protocol.[0].average_from=18.0")
anet_cli_test(scene_defects_core_quick 0 "anet: 2000 steps \\(t = 20\\)"
  run ../../scenes/defects_core.scene -o ${CMAKE_CURRENT_BINARY_DIR}/scene_defects_core
  ${anet_small} --set network.keep=0.97
  "--set=protocol.[0].time=20.0" "--set=protocol.[0].average_from=18.0")
# Scenes whose purpose is a picture draw one (issue 15): the folded diluted
# sheet of defects_core and the final shape of a stochasticity sample, each
# final.png at the default 1280 x 720, in the quick versions above.
foreach(name defects_core stochasticity_core)
  add_test(NAME cli_scene_${name}_picture
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/scene_picture.sh $<TARGET_FILE:anet>
            ${CMAKE_CURRENT_BINARY_DIR}/scene_${name}_picture final.png 1280 720
            ../../scenes/${name}.scene ${anet_small}
            "--set=protocol.[0].time=20.0" "--set=protocol.[0].average_from=18.0"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)
endforeach()
