name: two clarification rounds narrow three bowls down to one
description: >
  Three bowls, two of them white. "The white one" keeps two bowls, so the robot asks again,
  naming what is left; "the one on the right" keeps one.
scene: three_bowls
turns:
  - point: [1, 2, 3]
  - user: "please wash that bowl"
    expect: "I see multiple bowls. Which bowl do you mean?"
    expect_state: awaiting_clarification
  - user: "the white one"
    expect: "Which white bowl do you mean: the left one or the right one?"
    expect_state: awaiting_clarification
  - user: "the one on the right"
    expect_call: "wash #bowl"
    expect_grounded: 3
    expect_state: resolved
