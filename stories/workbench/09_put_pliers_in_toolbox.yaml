name: put the pointed pliers into the toolbox
description: >
  A two-argument request: the object is pointed at and named, the container is named. The
  call puts the pliers in the toolbox.
domain: workbench
scene: toolbox_bench
turns:
  - point: [2]
  - user: "put the pliers in the toolbox"
    expect_call: "put #pliers, toolbox"
    expect_grounded: 2
    expect_state: resolved
