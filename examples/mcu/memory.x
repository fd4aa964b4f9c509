/* Memory map of QEMU's `mps2-an386` machine (ARM MPS2 board, AN386 FPGA image, Cortex-M4).
 *
 * Source: QEMU hw/arm/mps2.c, mps2_common_init(), case FPGA_AN385/FPGA_AN386:
 *   make_ram(ssram1,  0x00000000, 0x400000)   ZBT SSRAM1    (mirror at 0x00400000)
 *   make_ram(ssram23, 0x20000000, 0x400000)   ZBT SSRAM 2&3 (mirror at 0x20400000)
 * Checked against the installed QEMU (7.2) with `info mtree`:
 *   0000000000000000-00000000003fffff (prio 0, ram): mps.ssram1
 *   0000000020000000-00000000203fffff (prio 0, ram): mps.ssram23
 *
 * SSRAM1 is RAM in QEMU; `-kernel` loads the ELF into it and the CPU boots from the
 * vector table at 0x0. We treat it as the code ("FLASH") region.
 * Not used here: 16 KiB block RAM at 0x01000000, 16 MiB PSRAM at 0x21000000.
 */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}

/* cortex-m-rt puts the initial stack pointer at the end of RAM by default
 * (_stack_start = ORIGIN(RAM) + LENGTH(RAM)), growing down towards .bss/.data. */
