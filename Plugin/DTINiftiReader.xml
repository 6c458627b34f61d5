<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <!-- pvpython names a proxy after its label: "DTI Nifti Reader" gives DTINiftiReader(). -->
    <SourceProxy name="DTINiftiReader" class="vtkDTINiftiReader" label="DTI Nifti Reader">
      <Documentation
        long_help="Reads NIfTI-1 volumes (.nii, .nii.gz): diffusion tensors from FSL dtifit, MRtrix3 dwi2tensor and DIPY in world RAS, and scalar, mask and DWI volumes in the same geometry."
        short_help="Read NIfTI tensors (FSL, MRtrix3, DIPY) and other NIfTI volumes.">
        Places every voxel through the file's voxel-to-world matrix (the sform when
        sform_code > 0, else the qform, else pixdim alone with a warning), in RAS millimetres,
        which ParaView's own NIfTI reader does not do. Six values a voxel are read as a
        symmetric tensor in the layout of Tensor Layout and the frame of Tensor Frame and
        rotated into world RAS axes (D_world = Q D Q^T): the 9-component active point array
        "Tensors". The point array "Mask" is 0 where the file's tensor is all zero (FSL and
        DIPY write zeros outside their brain mask) and 1 elsewhere; use it as the Mask Array
        of DTI Fiber Tracking. A dtifit _V1 file is read with its _V2 (or _V3) and _L1, _L2,
        _L3 siblings as D = sum L_i v_i v_i^T. Other volumes (FA, masks, DWI series) become
        the point array "ImageScalars" (every volume a component). Field data record the
        layout, the frame, the voxel-to-world matrix and its source, and the rotation
        applied. See docs/nifti-tensors.md.
      </Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1"
        animateable="0" panel_visibility="never">
        <FileListDomain name="files" />
        <Documentation>The .nii or .nii.gz file to read (for a dtifit set: the _V1 file).</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="TensorLayout" label="Tensor Layout" command="SetTensorLayout"
        number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Auto" />
          <Entry value="1" text="Lower Triangle (NIfTI, DIPY)" />
          <Entry value="2" text="Upper Triangle (FSL)" />
          <Entry value="3" text="Diagonal First (MRtrix3)" />
          <Entry value="4" text="Full 3x3" />
          <Entry value="5" text="DTIFit Eigen Set" />
          <Entry value="6" text="Not A Tensor" />
        </EnumerationDomain>
        <Documentation>
          How the values of a voxel make a tensor. Lower Triangle: xx xy yy xz yz zz (NIfTI
          intent 1005 NIFTI_INTENT_SYMMATRIX, DIPY, DTI-TK). Upper Triangle: xx xy xz yy yz zz
          (FSL dtifit --save_tensor). Diagonal First: xx yy zz xy xz yz (MRtrix3 dwi2tensor).
          Full 3x3: nine values, row-major. DTIFit Eigen Set: the _V1 file with its _V2 (or
          _V3) and _L1 _L2 _L3 siblings. Not A Tensor: every volume as a component of
          "ImageScalars". Auto: a _V1 name gives the eigen set; intent 1005 or a 5-D file with
          dim[5] = 6 gives Lower Triangle; intent 1004 or 5-D with dim[5] = 9 gives Full 3x3;
          a 4-D file with 6 volumes and no intent is a guess: Diagonal First when its
          description starts with "MRtrix" (as mrconvert writes it), Upper Triangle (FSL)
          otherwise, then checked against the values (a tensor's diagonal entries are
          positive: the order in which they are, in at least 97% of the voxels, wins over a
          header guess below 90%), with a warning; anything else is read as scalars. Layout
          Information says what was chosen.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="TensorFrame" label="Tensor Frame" command="SetTensorFrame"
        number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Auto" />
          <Entry value="1" text="World" />
          <Entry value="2" text="FSL Voxel" />
        </EnumerationDomain>
        <Documentation>
          The axes the tensor values are expressed in. World: the scanner (RAS) axes of the
          voxel-to-world matrix, as MRtrix3 writes tensors. FSL Voxel: the image's voxel axes
          with x negated when the determinant of the voxel-to-world matrix is positive, the
          frame of FSL's bvecs, of dtifit's tensors and eigenvectors, and of DIPY's fits made
          with FSL bvecs; they are rotated into world by the polar rotation of the matrix.
          Auto: the frame of the layout's tool (World for Diagonal First and Full 3x3, FSL
          Voxel for the triangles and the eigen set).
        </Documentation>
      </IntVectorProperty>
      <!-- No FileListDomain on the gradient files: a second file property makes ParaView's
           file-name logic (OpenDataFile, state files) lose FileName (TestNiftiTensors). -->
      <StringVectorProperty name="BValuesFile" label="B Values File" command="SetBValuesFile"
        number_of_elements="1" default_values="" animateable="0">
        <Documentation>
          FSL's .bval file of a DWI series (as dcm2niix and mrconvert -export_grad_fsl write
          it): one b-value (s/mm^2) per volume. Set it with B Vectors File; the file is then
          read as a DWI series (Tensor Layout Auto reads every volume as a component of
          "ImageScalars") and the field arrays "DWIBValues" and "DWIGradients" give DTI Tensor
          Estimation its gradient scheme. Empty: no gradients.
        </Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="BVectorsFile" label="B Vectors File"
        command="SetBVectorsFile" number_of_elements="1" default_values="" animateable="0">
        <Documentation>
          FSL's .bvec file: three rows of one value per volume (or one row of three per
          volume), in FSL's frame (the image's voxel axes, x negated when the determinant of
          the voxel-to-world matrix is positive). The reader rotates them into the output's
          axes (world RAS, or the voxel axes for Voxel Space) by the same rule as FSL-frame
          tensors: "DWIGradients". A count that differs from the file's volumes is an error.
        </Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="LayoutInformation" label="Layout Information"
        command="GetLayoutInformation" information_only="1" panel_visibility="default">
        <Documentation>
          What the reader decided for this file, in one line: the layout, the frame and the
          source of the voxel-to-world matrix (sform, qform or pixdim). A layout that Auto had
          to guess starts with "Guess:" and ends with how to change it; the warning and the
          field data array LayoutReason say why it was chosen.
        </Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="OutputSpace" label="Output Space" command="SetOutputSpace"
        number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="RAS" />
          <Entry value="1" text="Voxel Space" />
        </EnumerationDomain>
        <Documentation>
          The space of the output points and tensors. RAS: world millimetres through the
          voxel-to-world matrix (the space of .tck files, of DTI Nrrd Reader's RAS output and
          of MRtrix3). Voxel Space: the voxel grid itself (origin 0, spacing the voxel size,
          axes x y z as ParaView's own NIfTI reader places it), tensors in the voxel axes.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NonFiniteSamples" command="SetNonFiniteSamples"
        number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Reject File" />
          <Entry value="1" text="Replace With Zero" />
        </EnumerationDomain>
        <Documentation>
          What a NaN or Inf value does. Reject File: an error and an empty output. Replace
          With Zero: every value of such a voxel (and its Mask) becomes 0, the point array
          "NonFiniteSample" marks them with 1, and a warning counts them.
        </Documentation>
      </IntVectorProperty>
      <Hints>
        <ReaderFactory extensions="nii nii.gz"
          file_description="DTI NIfTI (FSL, MRtrix3, DIPY tensors; scalars) with orientation" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
