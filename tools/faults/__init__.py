"""Fault runs of the conversation store against real chat processes (store_faults.py)."""
