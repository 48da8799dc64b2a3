# Raspberry Pi 4 (Cortex-A72) running a 32-bit armhf userland.
set(KESTREL_BOARD_ARCH "armhf")
