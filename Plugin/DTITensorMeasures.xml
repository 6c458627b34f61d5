<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="DTITensorMeasures" class="vtkDTITensorMeasures"
      label="DTI Tensor Measures">
      <Documentation
        long_help="Eigenvalues, eigenvectors and anisotropy measures of a diffusion tensor array."
        short_help="DTI eigen-analysis and anisotropy measures.">
        Adds the arrays you select, computed from a tensor array of 9 (row-major) or 6
        (XX, YY, ZZ, XY, YZ, XZ) components, on the same attribute (points or cells) as the
        tensors: eigenvalues, e1, e2, e3, FA, RA, cl, cp, cs, normalized eigenvalues, mean
        diffusivity, the direction-encoded colour |e1| x FA, and a tensor status. An array that
        is off is not computed. Negative eigenvalues are clamped at 0 for the measures; tensors
        with NaN or Inf entries give zeros and a warning.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataSet" />
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="any-except-field"
          number_of_components="6,9" />
        <Documentation>Any dataset with a tensor point or cell array (6 or 9 components).</Documentation>
      </InputProperty>
      <StringVectorProperty name="Tensors" label="Tensors" command="SetInputArrayToProcess"
        number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Tensors" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          The tensor array: a point or cell array of 9 or 6 components (field arrays are not
          offered). Defaults to the active tensors; a selection that names a field array (an
          older state) falls back to them with a warning.
        </Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="ComputeEigenvalues" command="SetComputeEigenvalues"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>"Eigenvalues": l1 &gt;= l2 &gt;= l3 (3 components, signed).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeE1" label="Compute E1" command="SetComputeE1"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>"E1": the principal eigenvector (unit length, sign arbitrary).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeE2" label="Compute E2" command="SetComputeE2"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>"E2": the second eigenvector; (E1, E2, E3) is right-handed.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeE3" label="Compute E3" command="SetComputeE3"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>"E3": the third eigenvector, E1 x E2.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeFA" label="Compute FA" command="SetComputeFA"
        number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>"FA": fractional anisotropy, in [0, 1].</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeRA" label="Compute RA" command="SetComputeRA"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>"RA": relative anisotropy sqrt(mu2) / (sqrt(2) mu1), in [0, 1].</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeCl" label="Compute Cl" command="SetComputeCl"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>"Cl": linear anisotropy (l1 - l2) / (l1 + l2 + l3).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeCp" label="Compute Cp" command="SetComputeCp"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>"Cp": planar anisotropy 2 (l2 - l3) / (l1 + l2 + l3).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeCs" label="Compute Cs" command="SetComputeCs"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>"Cs": spherical measure 3 l3 / (l1 + l2 + l3).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeNormalizedEigenvalues"
        command="SetComputeNormalizedEigenvalues" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          "NormalizedEigenvalues": l_i / (l1 + l2 + l3), the paper's Eq. (1) (3 components).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeMeanDiffusivity" command="SetComputeMeanDiffusivity"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>"MeanDiffusivity": trace / 3, in the tensor's units.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeDirectionColor" command="SetComputeDirectionColor"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          "DirectionColor": |e1| as red, green, blue, weighted by FA (unsigned char). Colour by
          it with Map Scalars off to see it directly on a slice.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeTensorStatus" command="SetComputeTensorStatus"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          "TensorStatus": 0 valid, 1 negative eigenvalues (clamped at 0 for the measures),
          2 zero tensor, 3 NaN or Inf entries (every derived value set to 0).
        </Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Eigen-analysis">
        <Property name="ComputeEigenvalues" />
        <Property name="ComputeE1" />
        <Property name="ComputeE2" />
        <Property name="ComputeE3" />
        <Property name="ComputeNormalizedEigenvalues" />
      </PropertyGroup>
      <PropertyGroup label="Measures">
        <Property name="ComputeFA" />
        <Property name="ComputeRA" />
        <Property name="ComputeCl" />
        <Property name="ComputeCp" />
        <Property name="ComputeCs" />
        <Property name="ComputeMeanDiffusivity" />
        <Property name="ComputeDirectionColor" />
        <Property name="ComputeTensorStatus" />
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="DTI" icon=":/DTIFibers/Icons/DTITensorMeasures.svg" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
