#!/usr/bin/env bash
# Print the path of a Python interpreter that has matplotlib and numpy, or fail with a clear message.
for py in /usr/bin/python3 "$(command -v python3 2>/dev/null)"; do
  [ -n "$py" ] && [ -x "$py" ] && "$py" -c "import matplotlib, numpy" 2>/dev/null && { echo "$py"; exit 0; }
done
echo "error: no Python interpreter with matplotlib and numpy found (install python3-matplotlib python3-numpy)" >&2
exit 1
