name: two objects of one verb are two calls, in the order said
description: >
  "give me the fork and the knife": both parts are carried out, as a sequence of API calls
  in one reply (the executive gets them in order); none is dropped.
scene:
  name: cutlery
  pointing: false
turns:
  - user: "give me the fork and the knife"
    expect_calls: ["carry fork", "carry knife"]
    expect_call: "carry knife"
    expect_state: resolved
  - user: "put the banana and the apple in the bowl"
    expect_calls: ["insert banana, bowl", "insert apple, bowl"]
    expect_state: resolved
