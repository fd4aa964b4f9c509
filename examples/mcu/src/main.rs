//! Bare-metal Cortex-M4F firmware running limbkin-core: `no_std`, `no_main`, and no
//! global allocator. It builds the PUMA 560 from static DH tables in fixed-capacity
//! storage and computes FK, the tip Jacobian, gravity torques, RNEA, the mass matrix,
//! ABA, a resolved-rate step and an IK solve in f32 (see `arm.rs`, shared with the host
//! reference). Under QEMU (`mps2-an386`), output and exit status go to the host through
//! semihosting; `crates/limbkin-core/examples/mcu_reference.rs` compares the printed
//! numbers with the f64 heap build.
//!
//! Output: one result per line, `name: v1 v2 ...` (`{:e}`). A panic or fault exits QEMU
//! with a non-zero status.

#![no_std]
#![no_main]

use core::panic::PanicInfo;

use cortex_m_rt::{entry, exception, ExceptionFrame};
use cortex_m_semihosting::{debug, heprintln, hprint, hprintln};
use limbkin_core::Fixed;

mod arm;

/// `core::fmt::Write` onto the semihosting console.
struct Console;

impl core::fmt::Write for Console {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        hprint!("{}", s);
        Ok(())
    }
}

#[entry]
fn main() -> ! {
    hprintln!("limbkin-mcu: start");
    // FPU: cortex-m-rt sets CPACR CP10/CP11 to full access before `main` on -eabihf
    // targets; read it back so the log shows it.
    // SAFETY: read-only access to an always-present System Control Block register.
    let cpacr = unsafe { (*cortex_m::peripheral::SCB::PTR).cpacr.read() };
    hprintln!("cpacr_cp10_cp11: {:#x}", (cpacr >> 20) & 0xf);
    hprintln!(
        "workspace_bytes: {}",
        core::mem::size_of::<limbkin_core::Workspace<f32, Fixed<6, 10>>>()
    );
    // the PUMA 560 in f32, fixed capacity (6 joints, 10 frames): no allocator anywhere
    match arm::run::<f32, Fixed<6, 10>>(&mut Console) {
        Ok(()) => hprintln!("limbkin-mcu: ok"),
        Err(e) => {
            heprintln!("limbkin-mcu: error: {}", e);
            debug::exit(debug::EXIT_FAILURE);
        }
    }
    debug::exit(debug::EXIT_SUCCESS);
    // Only reached without a semihosting host (e.g. on hardware with no debugger).
    loop {
        cortex_m::asm::wfi();
    }
}

/// Print the panic through semihosting (stderr) and make QEMU exit with failure.
#[panic_handler]
fn panic(info: &PanicInfo) -> ! {
    heprintln!("panic: {}", info);
    debug::exit(debug::EXIT_FAILURE);
    loop {
        cortex_m::asm::bkpt();
    }
}

/// A fault would otherwise spin forever under QEMU: report it and exit with failure.
#[exception]
unsafe fn HardFault(ef: &ExceptionFrame) -> ! {
    heprintln!("hardfault: {:?}", ef);
    debug::exit(debug::EXIT_FAILURE);
    loop {
        cortex_m::asm::bkpt();
    }
}

/// Any unexpected exception or interrupt.
#[exception]
unsafe fn DefaultHandler(irqn: i16) {
    heprintln!("unexpected exception/irq: {}", irqn);
    debug::exit(debug::EXIT_FAILURE);
}
