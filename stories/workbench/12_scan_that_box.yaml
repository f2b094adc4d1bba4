name: scan the pointed box
description: >
  A named object among the pointed candidates: "scan that box" grounds the box.
domain: workbench
scene: toolbox_bench
turns:
  - point: [4, 5]
  - user: "scan that box"
    expect_call: "scan #box"
    expect_grounded: 5
    expect_state: resolved
