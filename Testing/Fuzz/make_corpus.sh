#!/bin/sh
# Regenerates Testing/Fuzz/corpus/ from the real files in Testing/Data/nrrd (SlicerDMRI's helix,
# ukftractography's DWI phantom) and a teem-tend helix: each real header, cropped to a few
# voxels, in every encoding, attached (one .nrrd) and detached (header, "\0DATA\0", data).
# The first byte of every seed selects the reader's options (see FuzzNrrdReader.cxx).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
data="$here/../Data/nrrd"
out="$here/corpus"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"
rm -f "$out"/seed-*

teem-unu crop -i "$data/helix-DTI.nhdr" -min 0 30 14 7 -max M 33 16 8 -o "$tmp/helix.nrrd"
teem-unu crop -i "$data/single_tensor.nhdr" -min 30 8 1 0 -max 32 9 2 M -o "$tmp/ukf.nrrd"
teem-tend helix -s 3 4 5 -ip 0.2 -0.3 0.25 -mp -0.3 0.1 0.4 -o "$tmp/tend.nrrd"
teem-unu slice -i "$tmp/tend.nrrd" -a 0 -p 0 -o "$tmp/conf.nrrd"
teem-unu convert -i "$tmp/conf.nrrd" -t short -o "$tmp/short.nrrd"

n=0
for source in helix ukf tend short; do
  for encoding in raw gzip bzip2 ascii hex; do
    n=$((n + 1))
    # attached: one file
    teem-unu save -i "$tmp/$source.nrrd" -f nrrd -e "$encoding" -o "$tmp/a.nrrd"
    { printf '\000'; cat "$tmp/a.nrrd"; } > "$out/seed-$source-$encoding.nrrd"
    # detached: the header names its data file "d"
    teem-unu save -i "$tmp/$source.nrrd" -f nrrd -e "$encoding" -o "$tmp/h.nhdr"
    data_file=$(sed -n 's/^data file: //p' "$tmp/h.nhdr")
    sed "s|^data file: .*|data file: d|" "$tmp/h.nhdr" > "$tmp/h2.nhdr"
    { printf '\005'; cat "$tmp/h2.nhdr"; printf '\000DATA\000'; cat "$tmp/$data_file"; } \
      > "$out/seed-$source-$encoding-detached"
  done
done
ls -l "$out"
