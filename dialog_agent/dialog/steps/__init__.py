"""The dialog steps (DESIGN §5): one module per kind of turn. Each step is a function
`step(ctx, conv, ...) -> Turn` that decides what to say and makes its transition through
the `ConversationState` methods; the manager only picks the step."""
