<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <!-- pvpython names a proxy after its label: "DTI Tractogram Reader" gives
         DTITractogramReader(). -->
    <SourceProxy name="DTITractogramReader" class="vtkDTITractogramReader"
      label="DTI Tractogram Reader">
      <Documentation
        long_help="Reads tractograms from MRtrix3 (.tck, with a .tsf on request), TrackVis (.trk) and TRX (.trx zip or directory) as polylines in world RAS millimetres."
        short_help="Read .tck, .trk and .trx tractograms.">
        One polyline per streamline, points in world RAS millimetres (the space of the
        plugin's tensor volumes, so fibers and volumes overlay), read once from the file
        into the output arrays without a second copy. .tck points are used as stored
        (float32); .trk points go from TrackVis voxmm (voxel corner origin) to RAS through
        vox_to_ras, the voxel_order reorientation and the half-voxel shift, as nibabel
        does (an empty voxel_order is LPS; an unset vox_to_ras is derived, with a
        warning). The cell array "FiberId" is each streamline's index in the file; .trk
        scalars and properties and .trx dpv and dps become point and cell arrays in their
        own value types, .trx groups the cell arrays "group_NAME" (1 for members). The
        header is field data (numbers as numeric arrays, text as string arrays), with
        "TractogramFormat" and, for .trk and .trx, the reference grid
        (ReferenceDimensions, ReferenceVoxelSize, ReferenceVoxelToRAS,
        ReferenceVoxelOrder) that DTI Tractogram Writer writes back. A truncated or
        inconsistent file gives one error naming the file and what is wrong, and an
        empty output. See docs/tractogram-formats.md.
      </Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1"
        animateable="0" panel_visibility="never">
        <FileListDomain name="files" />
        <Documentation>The .tck, .trk or .trx file (or .trx directory) to read.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="ScalarFileName" label="Scalar File Name"
        command="SetScalarFileName" number_of_elements="1" default_values="" animateable="0">
        <FileListDomain name="files" />
        <Hints>
          <FileChooser extensions="tsf" file_description="MRtrix3 track scalar files" />
        </Hints>
        <Documentation>
          An MRtrix3 track scalar file (.tsf, e.g. from tcksample) of the same streamlines
          as the .tck: read as a float point array named after the file (without .tsf).
          Its streamlines and their lengths must match the .tck's. Empty (the default):
          none. Only for .tck files.
        </Documentation>
      </StringVectorProperty>
      <Hints>
        <ReaderFactory extensions="tck trk trx"
          file_description="Tractograms (MRtrix3 .tck, TrackVis .trk, TRX .trx)" />
        <!-- Fibers come up lit and shadowed, as the plugin's tracked fibers do. -->
        <RepresentationType view="RenderView" type="Illuminated Shadowed Lines" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
