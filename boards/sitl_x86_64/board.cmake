# Desktop simulation board: native toolchain, default capacities.
set(KESTREL_BOARD_ARCH "x86_64")
