name: the scene file's own pointing is used when the story sends none
description: >
  two_cups points at both cups by itself (pointed: [1, 2] in the JSON); no point event is
  needed. "That" -> "Which cup do you mean?" -> "the green one".
scene: two_cups
turns:
  - user: "get me that"
    expect: "Which cup do you mean?"
    expect_state: awaiting_clarification
  - user: "the green one"
    expect_call: "carry #cup"
    expect_grounded: 2
    expect_state: resolved
