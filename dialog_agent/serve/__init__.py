"""`dialog-agent serve`: the dialog manager as an HTTP + WebSocket service (docs/serve.md).

`app.create_app` builds the FastAPI app from a manager factory and a store; the modules
beside it each hold one part: request/response bodies (`schemas`), the NLU micro-batcher
(`batching`), per-conversation locks (`locks`), WebSocket fan-out (`events`), the token,
size and bind checks (`security`), the store opener (`stores`) and the conversation
operations the endpoints call (`conversations`).
"""
