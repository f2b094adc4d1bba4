"""dialog-agent: task-oriented multimodal robot dialog with pointing and clarification."""

__version__ = "0.1.0"
