<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <!-- pvpython names a proxy after its label: "DTI Nrrd Reader" gives DTINrrdReader(). -->
    <SourceProxy name="DTINrrdReader" class="vtkDTINrrdReader" label="DTI Nrrd Reader">
      <Documentation
        long_help="Reads NRRD volumes (.nrrd, .nhdr) with Teem: DTI tensors with their orientation, measurement frame and mask; scalar, vector and DWI volumes."
        short_help="Read DTI and other NRRD volumes.">
        Parses the file with Teem's nrrd library (every encoding, detached and multi-file
        data, every sample type, both endians). Tensor kinds (3D-symmetric-matrix,
        3D-masked-symmetric-matrix, 3D-matrix) become the 9-component active tensor point
        array "Tensors", rotated by the measurement frame into the output space; the masked
        kind's confidence becomes the point array "Mask". 3-vectors become "Vectors" (rotated
        the same way); scalars, label maps and DWI series become "ImageScalars" or "DWI" with
        the file's sample type (a DWI keeps its b-value and gradient table as field data).
        Space origin and space directions (rotations and flips included) place every voxel
        through the image's direction matrix. Field data record the file and output spaces,
        the measurement frame and the rotation applied, centerings and units.
        See docs/nrrd-reader.md.
      </Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1"
        animateable="0" panel_visibility="never">
        <FileListDomain name="files" />
        <Documentation>The .nrrd or .nhdr file to read.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="OutputSpace" command="SetOutputSpace" number_of_elements="1"
        default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="RAS" />
          <Entry value="1" text="File Space" />
        </EnumerationDomain>
        <Documentation>
          The space of the output points, vectors, tensors and gradients. RAS
          (right-anterior-superior, the convention of .tck files and Slicer's display):
          LPS and LAS files are converted by negating x and y, or x. File Space: the
          coordinates of the file's own "space" as they are. Files without an anatomical
          space (scanner-xyz, 3D-right-handed, none) are always kept as they are.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ApplyMeasurementFrame" command="SetApplyMeasurementFrame"
        number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>
          Rotate vectors, tensors and DWI gradients by the header's measurement frame, as the
          NRRD specification says (D_world = M D M^T, the frame vectors being the columns of
          M). Turn off only for files whose frame is known to be wrong: the values are then
          taken as already oriented in the file's space.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NonFiniteSamples" command="SetNonFiniteSamples"
        number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Reject File" />
          <Entry value="1" text="Replace With Zero" />
        </EnumerationDomain>
        <Documentation>
          What a NaN or Inf sample does. Reject File: an error and an empty output. Replace
          With Zero: every value of such a voxel (and its Mask) becomes 0, the point array
          "NonFiniteSample" marks them with 1, and a warning counts them.
        </Documentation>
      </IntVectorProperty>
      <Hints>
        <ReaderFactory extensions="nrrd nhdr"
          file_description="DTI NRRD (tensors, DWI, scalars) with orientation" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
