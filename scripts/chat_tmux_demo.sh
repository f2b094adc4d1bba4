#!/usr/bin/env bash
# Drive `dialog-agent chat` through a real terminal (tmux) for a two-turn clarification
# dialog on the demo kitchen table, print the captured screen, and check the result:
#
#   /point 3 4              the user points at the red and the green cup
#   bring me that           -> "Which cup do you mean?"
#   the green one           -> carry #cup, grounded in cup #4 with box [410, 270, 490, 370]
#
# Why a terminal and not a pipe: the chat must work for a person at a TTY (prompt, line
# editing, rich output at the terminal's width); tmux gives a real pseudo-terminal and lets
# a script type into it and read the screen back.
#
# Usage: scripts/chat_tmux_demo.sh [extra chat options, e.g. --model DIR]
# Env:   CHAT_CMD (default "dialog-agent chat"), QUERY (default "bring me that"),
#        WAIT_S (seconds to wait for each reply, default 90), SCREEN_FILE (also save the screen).
# Exit:  0 when the dialog ended in the expected grounded call, 1 otherwise.
set -euo pipefail

CHAT_CMD=${CHAT_CMD:-dialog-agent chat}
QUERY=${QUERY:-bring me that}
WAIT_S=${WAIT_S:-90}
SESSION="chat-demo-$$"
command -v tmux >/dev/null || { echo "chat_tmux_demo: tmux is not installed" >&2; exit 1; }

cleanup() { tmux kill-session -t "$SESSION" 2>/dev/null || true; }
trap cleanup EXIT

# A wide, tall window so nothing wraps; `exec bash` keeps the pane after the chat exits.
tmux new-session -d -s "$SESSION" -x 110 -y 60 \
    "COLUMNS=110 $CHAT_CMD --scene kitchen_table $*; echo \"[chat exited with \$?]\"; sleep 600"

screen() { tmux capture-pane -p -t "$SESSION" -S - -E - | sed -e :a -e '/^\n*$/{$d;N;ba' -e '}'; }
prompts() { screen | grep -c '^you>' || true; }

# Wait until the chat shows its prompt for the n-th time (it has handled n-1 lines).
wait_prompt() {
    local want=$1 waited=0
    until [ "$(prompts)" -ge "$want" ]; do
        if screen | grep -q '^\[chat exited'; then
            echo "chat_tmux_demo: the chat exited early" >&2; screen; exit 1
        fi
        sleep 0.5; waited=$((waited + 1))
        if [ "$waited" -ge $((WAIT_S * 2)) ]; then
            echo "chat_tmux_demo: no prompt #$want after ${WAIT_S}s" >&2; screen; exit 1
        fi
    done
}

type_line() { tmux send-keys -t "$SESSION" -l "$1"; tmux send-keys -t "$SESSION" Enter; }

wait_prompt 1
type_line "/point 3 4";     wait_prompt 2
type_line "$QUERY";         wait_prompt 3
type_line "the green one";  wait_prompt 4
type_line "/quit"
sleep 1

captured=$(screen)
printf '%s\n' "$captured"
[ -n "${SCREEN_FILE:-}" ] && printf '%s\n' "$captured" > "$SCREEN_FILE"

ok=1
grep -q 'Which cup do you mean?' <<<"$captured" || { echo "MISSING: the question 'Which cup do you mean?'" >&2; ok=0; }
grep -q 'carry #cup' <<<"$captured" || { echo "MISSING: the API call 'carry #cup'" >&2; ok=0; }
grep -q 'grounded object: #4 cup (green)  box \[410, 270, 490, 370\]' <<<"$captured" \
    || { echo "MISSING: the green cup (#4) as the grounded object" >&2; ok=0; }
if [ "$ok" = 1 ]; then echo "chat_tmux_demo: OK (two-turn clarification ended in carry #cup -> #4)"; exit 0; fi
echo "chat_tmux_demo: FAILED" >&2
exit 1
