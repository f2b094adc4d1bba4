name: an answer that keeps several candidates is acknowledged with what is left
description: >
  A cup, another cup and a bottle are pointed at; "the green one" keeps two different
  objects, so the next question names them; naming one of them resolves the request.
scene: kitchen_table
turns:
  - point: [3, 4, 8]
  - user: "bring me that"
    expect: "Please point exactly to the object you refer to or describe it."
    expect_state: awaiting_clarification
  - user: "the green one"
    expect: "Which one do you mean: the green cup or the green bottle?"
    expect_state: awaiting_clarification
  - user: "the cup"
    expect_call: "carry #cup"
    expect_grounded: 4
    expect_state: resolved
