# NVIDIA Jetson Orin NX companion computer (Cortex-A78AE, aarch64).
set(KESTREL_BOARD_ARCH "aarch64")
