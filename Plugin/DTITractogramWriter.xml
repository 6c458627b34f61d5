<ServerManagerConfiguration>
  <ProxyGroup name="writers">
    <WriterProxy name="DTITractogramWriter" class="vtkDTITractogramWriter"
      label="DTI Tractogram Writer">
      <Documentation
        long_help="Writes polylines as a tractogram: MRtrix3 .tck (point arrays as .tsf on request), TrackVis .trk or TRX .trx, chosen by the file's extension."
        short_help="Write .tck, .trk and .trx tractograms.">
        Every line cell is a streamline (its points are taken as RAS millimetres, as
        DTI Tractogram Reader and DTI Fiber Tracking give them); other cells are skipped
        with a warning. .tck: float32 points, the header keys of a .tck that was read
        kept; with Write Point Arrays As Tsf each one-component point array also as
        STEM_NAME.tsf. .trk: point arrays as scalars and cell arrays as properties in
        float32 (ten of each at most); the reference grid from the Reference properties
        when Reference Dimensions is set, else from the input's field data (a .trk or
        .trx that was read), else from the fibers' bounds at 1 mm in RAS; points go
        through the inverse of nibabel's voxmm to RAS affine. .trx: an uncompressed zip
        with float32 (or float64) positions, uint32 (or uint64) offsets, point and cell
        arrays as dpv and dps, group_NAME arrays as groups. FiberId is not written (the
        reader makes it again). See docs/tractogram-formats.md.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" panel_visibility="never">
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>The fibers to write (polylines).</Documentation>
      </InputProperty>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1"
        panel_visibility="never">
        <Documentation>The file to write; .tck, .trk or .trx chooses the format.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="WritePointArraysAsTsf" command="SetWritePointArraysAsTsf"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          .tck only: also write every one-component point array as an MRtrix3 track scalar
          file STEM_NAME.tsf beside the .tck (float32, one value a vertex).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Offsets64" command="SetOffsets64" number_of_elements="1"
        default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          .trx only: write the offsets as uint64 instead of uint32 (uint32 holds up to
          4294967295 vertices).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ReferenceDimensions" command="SetReferenceDimensions"
        number_of_elements="3" default_values="0 0 0" panel_visibility="advanced">
        <Documentation>
          .trk and .trx: the voxel grid's dimensions. 0 0 0 (the default): the grid of the
          input's field data (a .trk or .trx read by DTI Tractogram Reader), else the
          fibers' bounds at 1 mm in RAS. Set all three to use the Reference properties.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ReferenceVoxelSize" command="SetReferenceVoxelSize"
        number_of_elements="3" default_values="1 1 1" panel_visibility="advanced">
        <Documentation>.trk and .trx: the voxel size in mm, with Reference Dimensions.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ReferenceVoxelToRAS" command="SetReferenceVoxelToRAS"
        argument_is_array="1"
        number_of_elements="16" default_values="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"
        panel_visibility="advanced">
        <Documentation>
          .trk and .trx: voxel (centre) indices to RAS mm, a 4x4 matrix row by row (the
          .trk vox_to_ras, the .trx VOXEL_TO_RASMM, a NIfTI sform), with Reference
          Dimensions.
        </Documentation>
      </DoubleVectorProperty>
      <StringVectorProperty name="ReferenceVoxelOrder" command="SetReferenceVoxelOrder"
        number_of_elements="1" default_values="RAS" panel_visibility="advanced">
        <Documentation>
          .trk: the voxel order, three letters of R/L, A/P, S/I (TrackVis's own default is
          LPS), with Reference Dimensions.
        </Documentation>
      </StringVectorProperty>
      <Hints>
        <WriterFactory extensions="tck trk trx"
          file_description="Tractograms (MRtrix3 .tck, TrackVis .trk, TRX .trx)" />
      </Hints>
    </WriterProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
