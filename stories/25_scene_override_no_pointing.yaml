name: labels listed with p = no are irrelevant
description: >
  The scene override turns pointing off while the file lists pointed cups: with p = no the
  result is a plain call without `#`, whatever the candidates.
scene:
  name: two_cups
  pointing: false
turns:
  - user: "bring me the cup"
    expect_call: "carry cup"
    expect_grounded: none
    expect_state: resolved
