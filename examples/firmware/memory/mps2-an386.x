/* QEMU mps2-an386 (Cortex-M4F): code in the 4 MiB SSRAM1 at 0, data in SSRAM2 at 0x20000000
   (4 MiB on the board; 64 KiB is plenty). */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 64K
}
