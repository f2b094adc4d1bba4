name: a gesture that hits nothing and a hammer the bench does not hold
description: >
  The gesture hits no object and the named hammer is nowhere in the scene: "I cannot see
  the hammer. Please point exactly to it."
domain: workbench
scene: toolbox_bench
turns:
  - point: []
  - user: "hand me the hammer"
    expect: "I cannot see the hammer. Please point exactly to it."
    expect_state: awaiting_clarification
