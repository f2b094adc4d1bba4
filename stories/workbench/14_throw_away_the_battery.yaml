name: throw away the pointed battery
description: >
  "throw this away" with one candidate: a generic reference grounds the one battery.
domain: workbench
scene: two_batteries
turns:
  - point: [1]
  - user: "throw this away, it's dead"
    expect_call: "throw #battery"
    expect_grounded: 1
    expect_state: resolved
