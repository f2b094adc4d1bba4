name: with confirmation, a correction after the call asks about the next candidate
description: >
  Confirmation mode: the first candidate was confirmed and the call went out; a correction
  asks about the other candidate before a new call goes out.
scene: two_cups
config:
  confirm: true
turns:
  - point: [1, 2]
  - user: "bring me the left cup"
    expect: "Do you mean the red cup?"
    expect_state: awaiting_confirmation
  - user: "yes"
    expect_call: "carry #cup"
    expect_grounded: 1
    expect_state: resolved
  - user: "no, the other one"
    expect: "Do you mean the green cup?"
    expect_state: awaiting_confirmation
  - user: "yes"
    expect_call: "carry #cup"
    expect_grounded: 2
    expect_state: resolved
