#!/usr/bin/env python3
"""Instructions (and an estimate of cycles) per call of every exported f32
function of the firmware image, run on an emulated Cortex-M4 with its FPU
(unicorn 2), at the assembled home of each mechanism: the closure solve and
the control step from a warm start 1e-3 rad (or m) away from it.

Usage: cycle_count.py ELF OUT_DIR OBJDUMP
  ELF      the release image (thumbv7em-none-eabihf)
  OUT_DIR  the firmware's build-script output (the generated <mechanism>.rs:
           HOME, ACTIVE/PASSIVE and the dimensions are read from there)
  OBJDUMP  llvm-objdump, for the mnemonic of every instruction (cycle model)

The cycle estimate is a simple Cortex-M4 model (ARM DDI 0439 table 3-1, zero
wait states): 1 cycle per instruction, 2 per single load/store, 1 + n for
ldm/stm/push/pop and vldm/vstm/vpush/vpop of n registers, 14 for vdiv/vsqrt,
3 for vmla/vmls/vfma/vfms, 7 for sdiv/udiv (2-12), and 2 more after every taken
branch (pipeline refill). It is an estimate, not a measurement: a real part
adds flash wait states (an STM32F4 at 168 MHz hides most behind its ART cache).
"""
import re
import struct
import subprocess
import sys

from elftools.elf.elffile import ELFFile
from unicorn import (UC_ARCH_ARM, UC_HOOK_CODE, UC_MODE_MCLASS, UC_MODE_THUMB, Uc)
from unicorn.arm_const import (UC_ARM_REG_LR, UC_ARM_REG_R0, UC_ARM_REG_R1, UC_ARM_REG_R2,
                               UC_ARM_REG_R3, UC_ARM_REG_SP, UC_CPU_ARM_CORTEX_M4)

MECHANISMS = ["four_bar", "planar_gough_stewart", "stewart_gough_6ups", "panda", "cassie_leg"]
FUNCTIONS = ["task_pose", "chain_poses", "constraint_residual", "stacked_jacobian",
             "constraint_jacobian", "manipulator_jacobian", "residual_and_passive_jacobian",
             "reduced_jacobian", "consistency", "solve_closure", "control_step"]
CLOCK_HZ = 168e6
STACK_TOP, STACK_SIZE = 0x2010_0000, 0x10_0000
DATA, DATA_SIZE = 0x3000_0000, 0x10_0000
STOP = 0x1000_0000  # the return address (code region: 0x4... is execute-never on M-profile)


def generated(out_dir, name):
    src = open(f"{out_dir}/{name}.rs").read()
    consts = {k: int(v) for k, v in re.findall(r"pub const (\w+): usize = (\d+);", src)}
    home = [float(v) for v in re.search(r"pub const HOME: \[f64; N\] = \[([^\]]*)\]", src)
                                     .group(1).replace("\n", " ").split(",") if v.strip()]
    def indices(which):
        body = re.search(rf"pub const {which}: \[usize; N_{which}\] = \[([^\]]*)\]", src).group(1)
        return [consts[t.strip().split("::")[-1]] if "::" in t else int(t)
                for t in body.split(",") if t.strip()]
    spatial = "Space::Spatial" in src
    return dict(home=home, active=indices("ACTIVE"), passive=indices("PASSIVE"),
                n_task=consts["N_TASK"], width=12 if spatial else 3)


def cycle_model(objdump, elf):
    """address -> estimated cycles of the instruction (without branch refills)."""
    cost = {}
    text = subprocess.run([objdump, "-d", "--no-show-raw-insn", elf], check=True,
                          capture_output=True, text=True).stdout
    for line in text.splitlines():
        m = re.match(r"\s*([0-9a-f]+):\s+(\S+)\s*(.*)", line)
        if not m:
            continue
        addr, op, args = int(m.group(1), 16), m.group(2).split(".")[0], m.group(3)
        regs = args.count(",") + 1 if "{" in args else 1
        if op in ("ldm", "stm", "ldmia", "stmia", "ldmdb", "stmdb", "push", "pop",
                  "vldmia", "vstmia", "vldmdb", "vstmdb", "vpush", "vpop"):
            if "-" in args:  # a register range d8-d15 / s16-s31
                a, b = re.findall(r"[rsd](\d+)", args)[:2]
                regs = int(b) - int(a) + 1
            c = 1 + regs
        elif op in ("vdiv", "vsqrt"):
            c = 14
        elif op in ("vmla", "vmls", "vfma", "vfms", "vnmla", "vnmls", "vfnma", "vfnms"):
            c = 3
        elif op in ("sdiv", "udiv"):
            c = 7
        elif (op.startswith("ldr") or op.startswith("str") or op in ("vldr", "vstr")):
            c = 2
        else:
            c = 1
        cost[addr] = c
    return cost


def main():
    elf_path, out_dir, objdump = sys.argv[1:4]
    elf = ELFFile(open(elf_path, "rb"))
    symbols = {s.name: s["st_value"] for s in elf.get_section_by_name(".symtab").iter_symbols()}
    uc = Uc(UC_ARCH_ARM, UC_MODE_THUMB | UC_MODE_MCLASS)
    uc.ctl_set_cpu_model(UC_CPU_ARM_CORTEX_M4)
    mapped = set()
    for seg in elf.iter_segments():
        if seg["p_type"] != "PT_LOAD" or seg["p_memsz"] == 0:
            continue
        start, end = seg["p_vaddr"] & ~0xFFF, (seg["p_vaddr"] + seg["p_memsz"] + 0xFFF) & ~0xFFF
        for page in range(start, end, 0x1000):
            if page not in mapped:
                uc.mem_map(page, 0x1000)
                mapped.add(page)
        uc.mem_write(seg["p_vaddr"], seg.data()[: seg["p_filesz"]])
    uc.mem_map(STACK_TOP - STACK_SIZE, STACK_SIZE)
    uc.mem_map(DATA, DATA_SIZE)
    uc.mem_map(STOP, 0x1000)
    cost = cycle_model(objdump, elf_path)
    state = {"n": 0, "cycles": 0, "next": None}

    def hook(_uc, address, size, _):
        if state["next"] is not None and address != state["next"]:
            state["cycles"] += 2  # the previous instruction was a taken branch
        state["n"] += 1
        state["cycles"] += cost.get(address, 1)
        state["next"] = address + size

    uc.hook_add(UC_HOOK_CODE, hook)
    # Stack use: fill with a pattern, find the lowest address that changed.
    pattern = b"\xa5" * STACK_SIZE

    def call(name, args, floats):
        """Call `name` with pointer arguments; floats[i] is written at args[i]."""
        uc.mem_write(DATA, bytes(DATA_SIZE))
        uc.mem_write(STACK_TOP - STACK_SIZE, pattern)
        for ptr, values in zip(args, floats):
            if values:
                uc.mem_write(ptr, struct.pack(f"<{len(values)}f", *values))
        sp = STACK_TOP - 0x100
        regs = [UC_ARM_REG_R0, UC_ARM_REG_R1, UC_ARM_REG_R2, UC_ARM_REG_R3]
        for reg, value in zip(regs, args):
            uc.reg_write(reg, value)
        for i, value in enumerate(args[4:]):
            uc.mem_write(sp + 4 * i, struct.pack("<I", value))
        uc.reg_write(UC_ARM_REG_SP, sp)
        uc.reg_write(UC_ARM_REG_LR, STOP | 1)
        state.update(n=0, cycles=0, next=None)
        uc.emu_start(symbols[name] | 1, STOP, count=50_000_000)
        used = uc.mem_read(STACK_TOP - STACK_SIZE, STACK_SIZE)
        low = next(i for i in range(STACK_SIZE) if used[i] != 0xA5)
        status = uc.reg_read(UC_ARM_REG_R0)
        return state["n"], state["cycles"], sp - (STACK_TOP - STACK_SIZE) - low, status

    def read(ptr, count):
        return list(struct.unpack(f"<{count}f", uc.mem_read(ptr, 4 * count)))

    slot = [DATA + i * 0x4000 for i in range(5)]
    print("| mechanism | function | instructions | est. cycles | stack, bytes | loop rate at 168 MHz | status |")
    print("|---|---|---:|---:|---:|---:|---:|")
    for m in MECHANISMS:
        g = generated(out_dir, m)
        home = g["home"]
        active = [home[i] for i in g["active"]]
        warm = [home[i] + 1e-3 for i in g["passive"]]
        call(f"mg_{m}_task_pose_f32", slot[:2], [home, None])
        desired = read(slot[1], g["width"])
        bump = {"four_bar": {2: 0.05}, "planar_gough_stewart": {0: 0.01, 2: 0.02}}.get(m, {2: 0.01})
        for i, d in bump.items():
            desired[i] += d
        gains = [2.0] * g["n_task"]
        for f in FUNCTIONS:
            name = f"mg_{m}_{f}_f32"
            if f == "solve_closure":
                args, values = slot[:2], [active, warm]
            elif f == "control_step":
                args, values = slot[:5], [active, warm, desired, gains, None]
            else:
                args, values = slot[:3], [home, None, None]
            n, cycles, stack, status = call(name, args, values)
            returns_status = f in ("reduced_jacobian", "consistency", "solve_closure", "control_step")
            print(f"| {m} | {f} | {n:,} | {cycles:,} | {stack:,} | "
                  f"{CLOCK_HZ / cycles / 1e3:,.1f} kHz | {status if returns_status else '-'} |")


if __name__ == "__main__":
    main()
