#!/usr/bin/env bash
# Instructions per RK4 step of the f32 core on the emulated Cortex-M4F, and
# the firmware's flash and RAM. A benchmark, not a test.
#
#   bash firmware/bench.sh
#
# Two images: the firmware (the reference scenario: what a user flashes and
# what tests/suites/20-ffi.sh runs), whose flash and stack are the figures
# held against the goals, and the benchmark image (cargo feature `bench`:
# the scenario, then the measurements), whose instruction counts and step
# stacks these are; its flash is shown beside, for information.
#
# Deterministic: QEMU has no DWT cycle counter, but with
# `-icount shift=0,align=off,sleep=off` every instruction advances virtual
# time by 2^0 = 1 ns, and the SysTick of mps2-an386 (core clock, SYSCLK
# 25 MHz) ticks every 40 ns, so instructions = ticks * 40 / 2^shift. The
# firmware checks that with a loop of known length (calibration line).
# Instructions are not cycles: on a real M4F multiply-accumulates, loads and
# branches take 1-3 cycles, and flash wait states add more.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
TARGET="${CARGO_TARGET_DIR:-$ROOT/target}"
FW_TARGET="$TARGET/firmware"
THUMB=thumbv7em-none-eabihf
OUT="$TARGET/firmware-bench"
mkdir -p "$OUT"

run_image() { # features elf output
  (cd firmware/rust && cargo build -q --release --features "$1" --target-dir "$FW_TARGET")
  cp "$FW_TARGET/$THUMB/release/dipteran-firmware" "$2"
  timeout 300 qemu-system-arm -machine mps2-an386 -nographic -monitor none \
    -semihosting-config enable=on,target=native -icount shift=0,align=off,sleep=off \
    -kernel "$2" >"$3" 2>&1
}
ELF="$OUT/firmware-mps2-an386.elf"
BENCH_ELF="$OUT/firmware-bench-mps2-an386.elf"
run_image mps2-an386 "$ELF" "$OUT/scenario.txt"
run_image mps2-an386,bench "$BENCH_ELF" "$OUT/run.txt"
# The benchmark image prints the same scenario first.
if ! diff -q <(grep -v '^#' "$OUT/scenario.txt") <(grep -v '^#' "$OUT/run.txt") >/dev/null; then
  echo "WARNING: the benchmark image's scenario lines differ from the firmware's"
fi

read -r _ _ cal_instr _ cal_ticks _ < <(grep '^# calibration' "$OUT/run.txt")
per_tick=$(( (cal_instr + cal_ticks / 2) / cal_ticks ))
echo "calibration: $cal_instr instructions = $cal_ticks SysTick ticks -> $per_tick instructions per tick (expected 40)"
[[ $per_tick -eq 40 ]] || echo "WARNING: unexpected tick rate"

# Goals of the performance issue (instructions, bytes).
goal_for() {
  case "$1" in
    averaged/be3) echo 25000 ;;
    averaged/be8) echo 60000 ;;
    time_resolved/be3) echo 2000 ;;
    time_resolved/be8) echo 3800 ;;
    *) echo - ;;
  esac
}
verdict() { # value goal
  if [[ "$2" == "-" ]]; then echo ""; elif (( $1 <= $2 )); then echo "met"; else echo "NOT met"; fi
}

echo
printf '%-48s %12s %10s  %s\n' "f32, one RK4 step" "instructions" "goal" ""
while read -r _ _ fidelity span ticks; do
  goal=$(goal_for "$fidelity/$span")
  case "$fidelity" in
    averaged) what="averaged, FIRMWARE phase rule (20 pts)" ;;
    time_resolved) what="time-resolved" ;;
    simulation_averaged_haltere) what="Simulation::step averaged + haltere" ;;
    *) what="$fidelity" ;;
  esac
  instructions=$(( ticks * 40 ))
  printf '%-48s %12d %10s  %s\n' "$what, $span" "$instructions" "$goal" "$(verdict "$instructions" "$goal")"
done < <(grep '^# ticks_per_step' "$OUT/run.txt")
echo "(be3 = ModelOptions::FIRMWARE: 3 Gauss-Jacobi stations; be8: 8 stations)"

echo
printf '%-48s %12s\n' "f32 pieces, per call (incl. ~17 loop)" "instructions"
while read -r _ _ name ticks100; do
  printf '%-48s %12d\n' "${name%_x100}" $(( (ticks100 * 40 + 50) / 100 ))
done < <(grep '^# ticks_per_call' "$OUT/run.txt")

sizes() { # elf -> vector_table text rodata data bss
  arm-none-eabi-size -A "$1" | awk '
    $1==".vector_table"{v=$2} $1==".text"{t=$2} $1==".rodata"{r=$2} $1==".data"{d=$2} $1==".bss"{b=$2}
    END{print v+0, t+0, r+0, d+0, b+0}'
}
read -r vectors text rodata data bss < <(sizes "$ELF")
read -r bench_vectors bench_text bench_rodata _ bench_bss < <(sizes "$BENCH_ELF")
bench_flash=$(( bench_vectors + bench_text + bench_rodata ))
stack=$(awk '/^# stack_high_water_bytes/{print $3}' "$OUT/run.txt")
scenario_stack=$(awk '/^# stack_high_water_scenario_bytes/{print $3}' "$OUT/scenario.txt")
step_averaged=$(awk '/^# step_stack_bytes averaged/{print $4}' "$OUT/run.txt")
step_flapping=$(awk '/^# step_stack_bytes time_resolved/{print $4}' "$OUT/run.txt")
flash=$(( text + rodata + vectors ))
echo
printf '%-48s %12s %10s  %s\n' "memory" "bytes" "goal" ""
printf '%-48s %12d %10d  %s\n' "flash, firmware (.vector_table+.text+.rodata)" "$flash" 49152 "$(verdict "$flash" 49152)"
printf '%-48s %12d %10s\n' "flash of the benchmark image (not flashed)" "$bench_flash" "-"
printf '%-48s %12d %10d  %s\n' "stack of one Simulation::step, averaged" "$step_averaged" 2048 "$(verdict "$step_averaged" 2048)"
printf '%-48s %12d %10d  %s\n' "stack of one Simulation::step, time-resolved" "$step_flapping" 2048 "$(verdict "$step_flapping" 2048)"
printf '%-48s %12d %10d  %s\n' "stack high-water, the firmware (scenario)" "$scenario_stack" 8192 "$(verdict "$scenario_stack" 8192)"
printf '%-48s %12d %10s\n' "stack high-water, benchmark image (scenario+bench)" "$stack" "-"
echo "(firmware: .vector_table $vectors + .text $text + .rodata $rodata; RAM .data $data + .bss $bss;"
echo " benchmark image: .text $bench_text + .rodata $bench_rodata, .bss $bench_bss;"
echo " the scenario: trim, linearization, modes, averaged and time-resolved runs;"
echo " a step's stack by painting below its caller's frame, within 64 bytes (benchmark image);"
echo " raw output in $OUT/scenario.txt (firmware) and $OUT/run.txt (benchmark image))"
