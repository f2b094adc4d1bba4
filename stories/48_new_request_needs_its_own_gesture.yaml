name: a new request about another object drops the question and asks about that object
description: >
  While "Which cup do you mean?" is open, "chuck that apple in the bin" names an object that
  is not one of the cups: it is a new request, not an answer. The robot says so, then asks
  for the apple, and a gesture at the apple grounds it.
scene: kitchen_table
turns:
  - point: [3, 4]
  - user: "bring me that"
    expect: "Which cup do you mean?"
    expect_state: awaiting_clarification
  - user: "chuck that apple in the bin"
    expect_note: "OK, I drop my question."
    expect: "I only see cups. Please point exactly to the apple."
    expect_state: awaiting_clarification
  - point: [1]
    after: 1.0
    expect_call: "throw #apple, bin"
    expect_grounded: 1
    expect_state: resolved
