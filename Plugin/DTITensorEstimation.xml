<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <!-- pvpython names a proxy after its label: "DTI Tensor Estimation" gives DTITensorEstimation(). -->
    <SourceProxy name="DTITensorEstimation" class="vtkDTITensorEstimation"
      label="DTI Tensor Estimation">
      <Documentation
        long_help="Fits a diffusion tensor to every voxel of a diffusion-weighted image (DWI): OLS, WLS, iterated WLS or non-linear least squares."
        short_help="Diffusion tensors from a DWI series.">
        Turns a diffusion-weighted series into tensors ready for DTI Fiber Tracking. The input
        is an image whose DWI array has one component per volume, with its gradient scheme in
        the field arrays "DWIBValues" and "DWIGradients": the DTI Nrrd Reader writes them for
        a DWI file (measurement frame applied), the DTI Nifti Reader with its B Values File
        and B Vectors File (FSL .bval / .bvec). Model S = S0 exp(-b g^T D g); a gradient whose
        length is not 1 scales its b by its squared length (MRtrix3's rule). The output has
        the input's geometry and the point arrays "Tensors" (9 components, mm^2/s, in world
        axes, active), "S0", "Residual" (RMS misfit relative to S0), "FitStatus" (0 ok, 1 not
        positive definite, 2 masked, 3 failed: no usable signal) and, on request, "FA" and
        "MeanDiffusivity". Voxels are fitted in parallel; the result does not depend on the
        number of threads.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData" />
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" />
        <Documentation>
          A DWI image: one point array with one component per volume and the field arrays
          DWIBValues and DWIGradients.
        </Documentation>
      </InputProperty>
      <StringVectorProperty name="DWIArray" label="DWI Array" command="SetInputArrayToProcess"
        number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars"
          input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          The diffusion-weighted signals: a point array with one component per volume (the DTI
          Nrrd Reader's "DWI", the DTI Nifti Reader's "ImageScalars"). Defaults to the active
          scalars.
        </Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="FitMethod" label="Fit Method" command="SetFitMethod"
        number_of_elements="1" default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="OLS" />
          <Entry value="1" text="WLS" />
          <Entry value="2" text="Iterated WLS" />
          <Entry value="3" text="NLLS" />
          <Entry value="4" text="RESTORE" />
        </EnumerationDomain>
        <Documentation>
          OLS: linear least squares on the log signal. WLS: weighted by the squared signal of
          a first OLS fit. Iterated WLS: weights from the previous fit, Iterations times
          (MRtrix3 dwi2tensor's default). NLLS: Levenberg-Marquardt on the signal itself,
          started from the WLS fit. RESTORE: NLLS with outlier rejection (Chang et al. 2005):
          volumes whose residual exceeds 3 Noise Sigma after a robust (Geman-McClure) fit are
          left out and the rest fitted again; needs Noise Sigma.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Iterations" command="SetIterations" number_of_elements="1"
        default_values="2">
        <IntRangeDomain name="range" min="1" max="20" />
        <Documentation>
          Iterated WLS only: how many times the weights are recomputed from the last fit
          (MRtrix3's -iter, default 2).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="NoiseSigma" label="Noise Sigma" command="SetNoiseSigma"
        number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          RESTORE only: the standard deviation of the noise, in the signals' units (e.g. the
          standard deviation of a background region times 1.5267 for magnitude images, as
          Chang et al. advise). Residuals beyond 3 of it are outliers. 0 (the default) is an
          error for RESTORE.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="B0Threshold" label="B0 Threshold" command="SetB0Threshold"
        number_of_elements="1" default_values="10">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          Volumes with b at or below this (s/mm^2) are b = 0 volumes; their mean is the S0
          guess. Scanners often write b = 5 or 10 for them.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaximumB" label="Maximum B" command="SetMaximumB"
        number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          Shells: volumes with b above this (s/mm^2) are left out of the fit, since the tensor
          model holds for b up to about 1500. 0 fits every shell.
        </Documentation>
      </DoubleVectorProperty>
      <StringVectorProperty name="MaskArray" label="Mask Array" command="SetMaskArray"
        number_of_elements="1" default_values="None" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" none_string="None"
          input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          Optional brain mask, a point array of one component: voxels where it is 0 are not
          fitted (tensor 0, FitStatus 2). None: no mask array.
        </Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="S0MaskThreshold" label="S0 Mask Threshold"
        command="SetS0MaskThreshold" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          A b0-threshold mask: voxels whose mean b = 0 signal is at or below this (in the
          signal's units) are background, not fitted (FitStatus 2). 0: off.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ComputeFA" label="Compute FA" command="SetComputeFA"
        number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>"FA": fractional anisotropy of the fitted tensors (DTI Tensor Measures' definition).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeMD" label="Compute MD" command="SetComputeMD"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>"MeanDiffusivity": trace / 3 of the fitted tensors, in mm^2/s.</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="SchemeInformation" label="Scheme Information"
        command="GetSchemeInformation" information_only="1" panel_visibility="default">
        <Documentation>
          The gradient scheme the last fit used: volumes, shells, b = 0 volumes, and whether b
          was scaled by the squared gradient length.
        </Documentation>
      </StringVectorProperty>
      <PropertyGroup label="Fit">
        <Property name="FitMethod" />
        <Property name="Iterations" />
        <Property name="NoiseSigma" />
        <Property name="B0Threshold" />
        <Property name="MaximumB" />
      </PropertyGroup>
      <PropertyGroup label="Mask">
        <Property name="MaskArray" />
        <Property name="S0MaskThreshold" />
      </PropertyGroup>
      <PropertyGroup label="Output">
        <Property name="ComputeFA" />
        <Property name="ComputeMD" />
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="DTI" icon=":/DTIFibers/Icons/DTITensorEstimation.svg" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
