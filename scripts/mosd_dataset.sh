# Sourced (not run) by the scripts that score the labelled mOSD frames: resolves the dataset
# folder and its mounts. `source scripts/mosd_dataset.sh ROOT` sets
#   data        DATA, or ROOT/data/mosd (the two frames bundled with the project)
#   extrinsics  EXTRINSICS, or DATA's extrinsics_calibrated_all.txt when it has one, or the
#               project's ROOT/data/mosd/extrinsics_calibrated_all.txt (all 45 learn frames)
# The full dataset is public: the modified Object Segmentation Database (mOSD, TU Wien) in
# PCL's data repository, https://github.com/PointCloudLibrary/data, folders
# segmentation/mOSD/learn (45 frames) and segmentation/mOSD/test (65 frames):
#   git clone --depth 1 https://github.com/PointCloudLibrary/data pcl_data
#   DATA=pcl_data/segmentation/mOSD/learn scripts/evaluate_mosd.sh out/mosd
mosd_root=${1:?mosd_dataset.sh: the project root}
data=${DATA:-$mosd_root/data/mosd}
if [[ -n ${EXTRINSICS:-} ]]; then
  extrinsics=$EXTRINSICS
elif [[ -f $data/extrinsics_calibrated_all.txt ]]; then
  extrinsics=$data/extrinsics_calibrated_all.txt
else
  extrinsics=$mosd_root/data/mosd/extrinsics_calibrated_all.txt
fi
[[ -d $data ]] || { echo "no mOSD folder $data (DATA=...; see scripts/mosd_dataset.sh)" >&2; exit 1; }
[[ -f $extrinsics ]] || { echo "no extrinsics table $extrinsics (EXTRINSICS=...)" >&2; exit 1; }
