/* QEMU mps2-an386 (hw/arm/mps2.c, shared with the AN385 image): ZBT SSRAM1, 4 MiB at 0x0000_0000,
   holds the vector table and the code; ZBT SSRAM2&3, 4 MiB at 0x2000_0000, holds data and stack.
   (Both are plain RAM in QEMU; on the FPGA board SSRAM1 is loaded like flash.) */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
