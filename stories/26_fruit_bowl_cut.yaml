name: a different verb, a hint among fruit
description: >
  Apple and orange pointed at; "cut this orange" names one of them.
scene: fruit_bowl
turns:
  - point: [1, 2]
  - user: "could you cut this orange for me?"
    expect_call: "cut #orange"
    expect_grounded: 2
    expect_state: resolved
