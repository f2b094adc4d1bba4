"""The dialog (DESIGN §5): the manager that routes input, the conversation state that owns
its transitions, the dialog steps, the words the steps read, request scope and the store."""
