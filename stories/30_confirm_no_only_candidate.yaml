name: "confirmation: no to the only candidate"
description: >
  One bottle pointed at; the user says no to it: there is no other candidate, so the robot
  asks to point again and the conversation ends without a call.
scene: kitchen_table
config:
  confirm: true
turns:
  - point: [8]
  - user: "can you bring me that bottle?"
    expect: "Do you mean the green bottle?"
    expect_state: awaiting_confirmation
  - user: "no, not that one"
    expect: "Then I do not know which object you mean. Please point exactly to it and tell me again."
    expect_kind: gave_up
    expect_state: gave_up
