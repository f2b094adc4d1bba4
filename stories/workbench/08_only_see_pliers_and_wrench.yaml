name: two candidates, none of them the named object
description: >
  Pliers and a wrench are pointed at but the user wants the hammer: the list says "pliers"
  without an article, a noun that is always plural.
domain: workbench
scene: toolbox_bench
turns:
  - point: [2, 3]
  - user: "give me the hammer"
    expect: "I only see pliers and a wrench. Please point exactly to the hammer."
    expect_state: awaiting_clarification
