/* The files between the host and the firmware (tests/qemu/host, target):
 * little-endian, as x86-64 and Cortex-M both are.
 *
 * Inputs, written by the host:
 *   "AMBCQIN1", u32 record count, then per record
 *   u32 name length, name ("<spec>\t<entry>"), u32 real size, u32 input count,
 *   u32 sample count, sample count x input count reals.
 * Outputs, written by the firmware:
 *   "AMBCQOU1", then records until the end of the file, each
 *   u32 kind, u32 name length, name ("<spec>\t<entry>\t<variant>"), u32 real size, and
 *   kind RESULTS: u32 output count, u32 sample count, sample count x output count reals;
 *   kind COST: u32 sample count, then per sample u32 repetitions n,
 *     u64 ticks of n calls, u64 ticks of n empty calls (ambc_qemu_empty),
 *     u32 stack bytes of one call (painted words found dirty);
 *   kind CALIBRATION (name empty, real size 0): u64 instructions, u64 ticks. */
#ifndef AMBC_QEMU_FILES_H
#define AMBC_QEMU_FILES_H

#define AMBC_QEMU_INPUT_MAGIC "AMBCQIN1"
#define AMBC_QEMU_OUTPUT_MAGIC "AMBCQOU1"
#define AMBC_QEMU_RECORD_RESULTS 1u
#define AMBC_QEMU_RECORD_COST 2u
#define AMBC_QEMU_RECORD_CALIBRATION 3u

#endif
