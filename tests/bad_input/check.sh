#!/bin/sh
# Usage: check.sh IMPINGE FILE.prm
# FILE.prm holds, on a line "# expect: TEXT", a text the error message must
# contain. impinge must exit with code 1, name the parameter file in its
# message, and must not create the output folder the file asks for.
impinge="$1"
prm="$2"
expect=$(sed -n 's/^# expect: //p' "$prm")
dir="bad_input_output_$(basename "$prm" .prm)"
rm -rf "$dir"
message=$("$impinge" "$prm" 2>&1)
code=$?
status=0
if [ "$code" -ne 1 ]; then
  echo "FAIL: exit code $code, expected 1"; status=1
fi
case "$message" in
  *"$expect"*) ;;
  *) echo "FAIL: message does not contain '$expect'"; status=1 ;;
esac
case "$message" in
  *"$prm"*) ;;
  *) echo "FAIL: message does not name the file $prm"; status=1 ;;
esac
if [ -e "$dir" ]; then
  echo "FAIL: the output folder $dir was created"; status=1
fi
echo "$message"
exit $status
