# GPU machine, after `source .gpu-b/install.sh` (source this too): unpack the warp kernels that
# benchmarks/warp_aot.py compiled ahead of time (carried as .gpu-kernels) into warp's kernel
# cache, so that the first env step loads them instead of compiling for minutes.
K=${1:-.gpu-kernels/kernels.tar.xz}
if [ -f "$K" ]; then
  D=$(python3 -c "import warp as wp; wp.config.quiet = True; wp.init(); print(wp.config.kernel_cache_dir)")
  mkdir -p "$D" && tar -xJf "$K" -C "$D" && echo "warp kernels from $K unpacked into $D ($(ls "$D" | wc -l) modules)"
else
  echo "no $K: warp compiles its kernels on first use"
fi
