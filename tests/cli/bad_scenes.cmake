# Bad scenes and bad --set overrides: exit code 2 and a one-line message
# "FILE:LINE: KEY: what is wrong" (or "--set 'KEY=VALUE': KEY: ...").
anet_cli_test(bad_syntax 2 "bad/syntax.scene:3: network: syntax error \\(the line reads: rows 12;\\)"
  info bad/syntax.scene)
anet_cli_test(bad_unknown_key 2
  "bad/unknown_key.scene:4: activity.forse: unknown key.*did you mean 'activity.force'"
  info bad/unknown_key.scene)
anet_cli_test(bad_misplaced_key 2
  "bad/misplaced_key.scene:3: force: unknown key.*did you mean 'activity.force'"
  info bad/misplaced_key.scene)
anet_cli_test(bad_wrong_type 2
  "bad/wrong_type.scene:3: network.rows: expected an integer, got a string"
  info bad/wrong_type.scene)
anet_cli_test(bad_float_for_int 2
  "bad/float_for_int.scene:4: network.cols: expected an integer, got a float"
  info bad/float_for_int.scene)
anet_cli_test(bad_out_of_range 2
  "bad/out_of_range.scene:5: network.keep: 1.5 is out of range: must be in \\(0, 1"
  info bad/out_of_range.scene)
anet_cli_test(bad_enum 2
  "bad/bad_enum.scene:3: activity.pattern: unknown pattern \"cor\": must be one of \"uniform\", \"core\", \"periphery\", \"patches\" \\(did you mean 'core'\\?\\)"
  info bad/bad_enum.scene)
anet_cli_test(bad_average_from 2
  "bad/average_from.scene:6: protocol.\\[1\\].average_from: 150 is out of range: must be in .0, time. \\(time = 100\\)"
  info bad/average_from.scene)
anet_cli_test(bad_empty_protocol 2
  "bad/empty_protocol.scene:3: protocol: the protocol is empty"
  info bad/empty_protocol.scene)
anet_cli_test(bad_set_not_a_number 2
  "--set 'activity.force=abc': activity.force: cannot read the value \"abc\".*expected a number"
  info --set activity.force=abc)
anet_cli_test(bad_set_out_of_range 2
  "--set 'network.keep=1.5': network.keep: 1.5 is out of range: must be in \\(0, 1"
  info --set network.keep=1.5)
anet_cli_test(bad_set_unknown_key 2
  "--set 'activity.forse=1': activity.forse: unknown key \\(did you mean 'activity.force'\\?\\)"
  info --set activity.forse=1)
anet_cli_test(bad_set_index 2
  "--set 'protocol.\\[3\\].time=5.0': protocol.\\[3\\]: index out of range"
  info "--set=protocol.[3].time=5.0")
anet_cli_test(bad_set_no_value 2 "--set 'network.rows': expected KEY=VALUE"
  info --set network.rows)
anet_cli_test(bad_set_in_file_scene 2
  "--set 'protocol.\\[0\\].time=50.0': protocol.\\[0\\].average_from: 90 is out of range"
  info bad/set_base.scene "--set=protocol.[0].time=50.0")
