//! Writes the `memory.x` of the selected machine for cortex-m-rt's `link.x`.
use std::{env, fs, path::PathBuf};

fn main() {
    let mps2 = env::var_os("CARGO_FEATURE_MPS2_AN386").is_some();
    let netduino = env::var_os("CARGO_FEATURE_NETDUINOPLUS2").is_some();
    let memory = match (mps2, netduino) {
        // QEMU mps2-an386: 4 MiB SSRAM1 at 0 (code), SSRAM2/3 at 0x20000000
        // (we use 256 KiB of it, as a board-sized RAM).
        (true, false) => {
            "MEMORY\n{\n  FLASH : ORIGIN = 0x00000000, LENGTH = 4M\n  RAM : ORIGIN = 0x20000000, LENGTH = 256K\n}\n"
        }
        // STM32F405 (netduinoplus2): 1 MiB flash, 128 KiB SRAM.
        (false, true) => {
            "MEMORY\n{\n  FLASH : ORIGIN = 0x08000000, LENGTH = 1M\n  RAM : ORIGIN = 0x20000000, LENGTH = 128K\n}\n"
        }
        _ => panic!("enable exactly one of the features mps2-an386, netduinoplus2"),
    };
    let out = PathBuf::from(env::var_os("OUT_DIR").expect("OUT_DIR"));
    fs::write(out.join("memory.x"), memory).expect("write memory.x");
    // cortex-m-rt's `device` feature includes the device's handler names
    // from device.x: the firmware names none (see `__INTERRUPTS`).
    fs::write(out.join("device.x"), "/* no device interrupt handlers */\n")
        .expect("write device.x");
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed=build.rs");
}
