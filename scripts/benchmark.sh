#!/bin/sh
# Installs what is missing (the test dependencies plus the peers: MRtrix3, DIPY, Teem,
# matplotlib), builds, and runs one of the benchmarks that the reports in docs/ come from:
#   ./scripts/benchmark.sh eigen      -> docs/eigen-solver-accuracy.md (table printed) and .png
#   ./scripts/benchmark.sh tracking   -> docs/tracking-accuracy.md and .png (about 10 minutes)
#   ./scripts/benchmark.sh filter     -> docs/tracking-accuracy.md headline tables (printed): the
#                                        DTI Fiber Tracking filter at its defaults against the
#                                        core and the peers (tracking_filter.py), then tracking,
#                                        curl and measures filters against their cores
#                                        (filter_rates.py); DTI_BEFORE_PLUGIN=/path/DTIFibers.so
#                                        (and DTI_BEFORE_CORE=/path/BenchTracking) add a build
#                                        to compare with (about 25 minutes)
#   ./scripts/benchmark.sh curl       -> docs/spiral-curl.md speed table (printed: the filter on
#                                        three workloads, 2 and 1 threads, then the core)
#   ./scripts/benchmark.sh curl-sampling -> docs/spiral-curl.md SamplesPerTurn table (printed)
#                                        and docs/spiral-curl-sampling.png
#   ./scripts/benchmark.sh tractogram -> docs/tractogram-formats.md speed and memory table
#   ./scripts/benchmark.sh nifti      -> docs/nifti-tensors.md speed and memory table
#   ./scripts/benchmark.sh tensor-fit -> docs/tensor-fitting.md error against run time (tables;
#                                        --plot TABLE PNG draws the figure)
#   ./scripts/benchmark.sh tract-profile -> docs/bundles.md DTI Tract Profile timing (printed: the
#                                        filter on all threads and on one, DIPY's afq_profile)
#   ./scripts/benchmark.sh fiber-selection -> docs/bundles.md DTI Fiber Selection timing (printed:
#                                        1M fibers x 100 points, the filter on 2 and 1 threads,
#                                        the core's BenchRegion, MRtrix3 tckedit on a .tck)
#   ./scripts/benchmark.sh tracking-regions -> docs/bundles.md regions during tracking (printed:
#                                        exclude / include regions in DTI Fiber Tracking against
#                                        tracking then DTI Fiber Selection, Brain-like phantom)
#   ./scripts/benchmark.sh rendering  -> docs/rendering-benchmark.md (table printed; long)
#   ./scripts/benchmark.sh shadow-map -> docs/rendering.md shadow map size table (printed) and
#                                        docs/shadow-map-accuracy.png
# Extra arguments go to the benchmark. Run on an idle machine: timings are wall clock.
. "$(dirname "$0")/common.sh"
DTI_PACKAGES="$DTI_PACKAGES mrtrix3 python3-dipy python3-nibabel python3-matplotlib teem-apps"
which=${1:-}
[ $# -gt 0 ] && shift
dti_install_dependencies
dti_build
case "$which" in
  eigen)
    "$DTI_BUILD/bin/BenchEigenSolvers" "$@" | tee "$DTI_BUILD/eigen-solvers.md"
    /usr/bin/python3 "$DTI_ROOT/Testing/Benchmarks/eigen_solver_plot.py" \
      "$DTI_ROOT/docs/eigen-solver-accuracy.png" < "$DTI_BUILD/eigen-solvers.md" ;;
  tracking) /usr/bin/python3 "$DTI_ROOT/Testing/Benchmarks/tracking_benchmark.py" --build "$DTI_BUILD" "$@" ;;
  filter)
    set --  "$@" ${DTI_BEFORE_PLUGIN:+--before "$DTI_BEFORE_PLUGIN"} \
      ${DTI_BEFORE_CORE:+--before-core "$DTI_BEFORE_CORE"}
    /usr/bin/python3 "$DTI_ROOT/Testing/Benchmarks/tracking_filter.py" --build "$DTI_BUILD" "$@"
    # shellcheck disable=SC2086 # the optional second plugin is two arguments
    pvpython "$DTI_ROOT/Testing/Benchmarks/filter_rates.py" --plugin "$(dti_plugin)" \
      ${DTI_BEFORE_PLUGIN:+--plugin "$DTI_BEFORE_PLUGIN"} \
      --core "$DTI_BUILD/bin/BenchTrackingWorkload" --eigen "$DTI_BUILD/bin/BenchEigenSolvers" \
      --workload circles-slice --workload helix-slice --workload brain-slice --rounds 3 ;;
  curl)
    fibers="$DTI_BUILD/helix-fibers.bin" # the helix workload's fibers, for the core benchmark
    for workload in "" "--step 1.0" "--fibers helix --dump $fibers"; do
      for threads in 2 1; do
        # shellcheck disable=SC2086 # the workload is several arguments
        VTK_SMP_BACKEND_IN_USE=STDThread pvpython "$DTI_ROOT/Testing/Benchmarks/spiral_curl_filter.py" \
          --plugin "$(dti_plugin)" --threads "$threads" $workload "$@"
      done
    done
    for threads in 2 1; do
      "$DTI_BUILD/bin/BenchSpiralCurl" "$threads" 9 "" "$fibers"
    done ;;
  curl-sampling)
    VTK_SMP_BACKEND_IN_USE=STDThread pvpython "$DTI_ROOT/Testing/Benchmarks/curl_sampling.py" \
      --plugin "$(dti_plugin)" --plot "$DTI_ROOT/docs/spiral-curl-sampling.png" "$@" ;;
  shadow-map)
    dti_with_display pvpython --dr "$DTI_ROOT/Testing/Benchmarks/shadow_map_accuracy.py" \
      --plugin "$(dti_plugin)" --plot "$DTI_ROOT/docs/shadow-map-accuracy.png" "$@" ;;
  tractogram)
    # docs/tractogram-formats.md: 1M streamlines x 100 points (1.2 GB .tck) read by the reader,
    # nibabel and MRtrix3 (--quick: 100k); the peers are installed by common.sh.
    /usr/bin/python3 "$DTI_ROOT/Testing/Benchmarks/tractogram_io.py" --plugin "$(dti_plugin)" "$@" ;;
  tensor-fit)
    # docs/tensor-fitting.md: DTI Tensor Estimation's core against MRtrix3 dwi2tensor, Teem tend
    # estim and DIPY TensorModel on synthetic DWI with known tensors (--full: 100k voxels).
    /usr/bin/python3 "$DTI_ROOT/Testing/Benchmarks/tensor_fit.py" --build "$DTI_BUILD" "$@" ;;
  nifti)
    # docs/nifti-tensors.md: DTI Nifti Reader against nibabel on a 4.4M-voxel tensor volume.
    /usr/bin/python3 "$DTI_ROOT/Testing/Benchmarks/nifti_reader.py" --build "$DTI_BUILD" "$@" ;;
  tract-profile)
    pvpython --dr "$DTI_ROOT/Testing/Benchmarks/tract_profile.py" \
      --plugin "$(dti_plugin)" "$@" ;;
  fiber-selection)
    for threads in 2 1; do
      pvpython "$DTI_ROOT/Testing/Benchmarks/fiber_selection.py" --plugin "$(dti_plugin)" \
        --threads "$threads" "$@"
    done
    "$DTI_BUILD/bin/BenchRegion" ;;
  tracking-regions)
    # docs/bundles.md: regions during DTI Fiber Tracking against selecting afterwards.
    pvpython "$DTI_ROOT/Testing/Benchmarks/tracking_regions.py" --plugin "$(dti_plugin)" "$@" ;;
  rendering) dti_with_display pvpython --dr "$DTI_ROOT/Testing/Benchmarks/BenchLineRendering.py" --plugin "$(dti_plugin)" "$@" ;;
  *) echo "usage: $0 eigen|tracking|filter|curl|curl-sampling|tractogram|nifti|tensor-fit|tract-profile|fiber-selection|tracking-regions|rendering|shadow-map [arguments]" >&2; exit 2 ;;
esac
