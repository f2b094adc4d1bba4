name: questions, chit-chat, needs and junk get a short reply and no API call
description: >
  Input that asks for no action is not forced into the object dialog: a question, a remark
  and noise get a reply saying what the robot can do (small talk such as "hello" gets a
  social reply instead: story 49), a stated need gets a suggestion, and
  "never mind" with nothing open a natural reply. The dialog stays idle throughout; the
  next real request works as usual.
scene: kitchen_table
turns:
  - point: [3, 4]
  - user: "what time is it?"
    expect: 'I cannot answer questions, but I can handle the objects around us. Tell me what to do, for example "bring me that cup", and point at the object.'
    expect_kind: info
    expect_state: idle
  - user: "I'm so hungry"
    expect: 'Shall I bring you something to eat? Point at it and say "bring me that".'
    expect_kind: info
    expect_state: idle
  - user: "the weather is lovely today"
    expect: 'I can only do things with the objects around us. Tell me what to do, for example "bring me that cup", and point at the object.'
    expect_state: idle
  - user: "%% ?! 42"
    expect_kind: info
    expect_state: idle
  - user: "never mind"
    expect: "All right, nothing to do then. Tell me when you need something."
    expect_state: idle
  - user: "bring me that"
    expect: "Which cup do you mean?"
    expect_state: awaiting_clarification
