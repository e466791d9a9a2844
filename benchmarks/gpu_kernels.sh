# GPU machine: unpack the warp kernels that benchmarks/warp_aot.py compiled ahead of time
# (carried as .gpu-kernels) into warp's kernel cache, so that the first env step loads them
# instead of compiling for minutes. Sourced by the gpu_*.sh and bimanual_evals.sh scripts (after
# `source .gpu-b/install.sh`); does nothing without the archive, and unpacks a given archive
# once per machine.
_K=${GPU_KERNELS:-.gpu-kernels/kernels.tar.xz}
if [ -f "$_K" ]; then
  _D=$(python3 -c "import warp as wp; wp.config.quiet = True; wp.init(); print(wp.config.kernel_cache_dir)" 2>/dev/null | tail -1)
  _M="$_D/.unpacked_$(md5sum "$_K" | cut -c1-12)"
  if [ -z "$_D" ]; then
    echo "gpu_kernels.sh: warp is not importable by python3 here; $_K not unpacked" >&2
  elif [ ! -f "$_M" ]; then
    mkdir -p "$_D" && tar -xJf "$_K" -C "$_D" && touch "$_M" \
      && echo "warp kernels from $_K unpacked into $_D"
  fi
fi
unset _K _D _M
