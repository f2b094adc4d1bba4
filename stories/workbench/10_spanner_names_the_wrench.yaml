name: a synonym grounds the call
description: >
  "spanner" is what many people call a wrench: the hint names the one wrench among the
  pointed candidates and grounds it without a question.
domain: workbench
scene: toolbox_bench
turns:
  - point: [2, 3]
  - user: "can you pass me the spanner?"
    expect_call: "carry #wrench"
    expect_grounded: 3
    expect_state: resolved
