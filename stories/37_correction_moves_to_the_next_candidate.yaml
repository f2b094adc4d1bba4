name: a correction after the call moves to the other candidate
description: >
  The call went out for one of two pointed cups; the user says it was the other one. The
  robot takes the next candidate of the same gesture with the same action. When no other
  candidate is left, it says so and waits for a new request.
scene: kitchen_table
turns:
  - point: [3, 4]
  - user: "fetch me the red cup"
    expect_call: "carry #cup"
    expect_grounded: 3
    expect_state: resolved
  - user: "no, the other one"
    expect_call: "carry #cup"
    expect_grounded: 4
    expect_state: resolved
  - user: "not that one either"
    expect: "I see no other object there than the green cup. Please point exactly to the one you mean."
    expect_state: idle
