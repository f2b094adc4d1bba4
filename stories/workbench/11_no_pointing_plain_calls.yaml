name: "no pointing gesture: plain calls, the scene as context"
description: >
  p = no: the call has no `#`. The drawer is a place the robot is never shown, so nothing is
  grounded; the bench holds one toolbox, so "open the toolbox" acts on that one.
domain: workbench
scene: toolbox_bench
turns:
  - point: none
  - user: "please open the drawer"
    expect_call: "open drawer"
    expect_grounded: none
    expect_state: resolved
  - user: "please open the toolbox"
    expect_call: "open toolbox"
    expect_grounded: 1
    expect_state: resolved
