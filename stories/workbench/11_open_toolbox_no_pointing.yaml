name: "no pointing gesture: a plain call"
description: >
  p = no: the call names the toolbox and grounds nothing; the robot finds it itself.
scene: ../../dialog_agent/domains/workbench/scenes/bench.json
turns:
  - point: none
  - user: "please open the toolbox"
    expect_call: "open toolbox"
    expect_grounded: none
    expect_state: resolved
