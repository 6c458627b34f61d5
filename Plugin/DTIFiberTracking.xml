<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="DTIFiberTracking" class="vtkDTIFiberTracking" label="DTI Fiber Tracking">
      <Documentation
        long_help="Streamline tractography along the principal eigenvector e1 of a trilinearly interpolated tensor field."
        short_help="DTI fiber tracking along e1.">
        Traces one polyline per seed along e1 of the tensor field, interpolated component by
        component (trilinear), its sign aligned with the previous direction at every stage.
        Integrators: Euler, Runge-Kutta 2 (midpoint), Runge-Kutta 4, adaptive Runge-Kutta 4(5)
        (Dormand-Prince) with error control. Every stopping test (anisotropy, angle, length,
        steps, volume, mask, invalid tensor) is applied at every stage of every step, and each
        fiber end reports why it stopped (cell array TerminationReason; the names are in the
        field array TerminationReasonNames). Seeds: the points of the optional Seed Source
        (Point Source, Line, Plane, a Slice, picked points), or, without one, every voxel of the
        volume or of one slice (Seeding Mode), optionally several jittered seeds per voxel.
        The output is ordered by seed and identical for any number of threads.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData" />
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" />
        <!-- Tensors are offered (and defaulted) from point arrays of 6 or 9 components only:
             never a scalar array of another source that was active when this one was made. -->
        <InputArrayDomain name="tensor_array" attribute_type="point" number_of_components="6,9" />
        <Documentation>
          An image (vtkImageData) with a tensor point array, in world coordinates; its origin,
          spacing and direction matrix are honoured.
        </Documentation>
      </InputProperty>
      <InputProperty name="SeedSource" label="Seed Source" command="SetInputConnection"
        port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataSet" />
        </DataTypeDomain>
        <Documentation>
          Optional. Any dataset whose points are the seeds (world coordinates, mm): Point
          Source, Line, Plane, the output of a Slice filter, picked points. When set, the
          built-in seeding (Seeding Mode and the properties below it) is not used.
        </Documentation>
        <Hints>
          <Optional />
        </Hints>
      </InputProperty>
      <StringVectorProperty name="Tensors" command="SetInputArrayToProcess"
        number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Tensors" input_domain_name="tensor_array">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          The tensor point array: 9 components (row-major) or 6 (XX, YY, ZZ, XY, YZ, XZ).
          Defaults to the active tensors.
        </Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="MaskArray" label="Mask Array" command="SetMaskArray"
        number_of_elements="1" default_values="None" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" none_string="None"
          input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          Optional point array (one component): voxels where it is 0 are outside. It restricts
          the seeds and stops fibers that leave it (nearest voxel; reason LeftMask). None: no
          mask.
        </Documentation>
      </StringVectorProperty>

      <ProxyProperty name="IncludeRegion" label="Include Region" command="SetIncludeRegion">
        <ProxyListDomain name="proxy_list">
          <Proxy group="implicit_functions" name="None" />
          <Proxy group="implicit_functions" name="Box" />
          <Proxy group="implicit_functions" name="Sphere" />
          <Proxy group="implicit_functions" name="Plane" />
          <Proxy group="implicit_functions" name="Cylinder" />
        </ProxyListDomain>
        <Documentation>
          Optional region of interest (Box, Sphere, Plane, Cylinder, with its 3D widget): a
          fiber is kept only if one of its segments passes through it (a Plane: crosses it),
          tested exactly on segments, not only at the points. Checked when the fiber is
          complete (RejectedSeeds MissedRegion). The same rule as DTI Fiber Selection: tracking
          with a region keeps exactly the fibers that selecting the output without it keeps.
        </Documentation>
      </ProxyProperty>
      <ProxyProperty name="ExcludeRegion" label="Exclude Region" command="SetExcludeRegion">
        <ProxyListDomain name="proxy_list">
          <Proxy group="implicit_functions" name="None" />
          <Proxy group="implicit_functions" name="Box" />
          <Proxy group="implicit_functions" name="Sphere" />
          <Proxy group="implicit_functions" name="Plane" />
          <Proxy group="implicit_functions" name="Cylinder" />
        </ProxyListDomain>
        <Documentation>
          Optional region (Box, Sphere, Plane, Cylinder): a fiber that passes through it is
          dropped, and its tracing stops as soon as it enters (RejectedSeeds ExcludeRegion),
          which saves the work when the region rejects most seeds.
        </Documentation>
      </ProxyProperty>
      <ProxyProperty name="EndRegion" label="End Region" command="SetEndRegion">
        <ProxyListDomain name="proxy_list">
          <Proxy group="implicit_functions" name="None" />
          <Proxy group="implicit_functions" name="Box" />
          <Proxy group="implicit_functions" name="Sphere" />
          <Proxy group="implicit_functions" name="Plane" />
          <Proxy group="implicit_functions" name="Cylinder" />
        </ProxyListDomain>
        <Documentation>
          Optional region (Box, Sphere, Cylinder, or a Plane: the side its normal points to):
          a fiber is kept only if its first or its last point lies in it.
        </Documentation>
      </ProxyProperty>

      <IntVectorProperty name="SeedingMode" command="SetSeedingMode" number_of_elements="1"
        default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Volume" />
          <Entry value="1" text="Slice" />
        </EnumerationDomain>
        <Documentation>
          Built-in seeding (no Seed Source): every voxel of the whole volume, or of one slice
          (the paper's Fig. 5: a whole slice seeded with short fibers). Seeds where the
          stopping measure is below the threshold, or outside the mask, give no fiber.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SeedSliceAxis" label="Seed Slice Axis" command="SetSeedSliceAxis"
        number_of_elements="1" default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="X (i)" />
          <Entry value="1" text="Y (j)" />
          <Entry value="2" text="Z (k)" />
        </EnumerationDomain>
        <Documentation>Seeding Mode Slice: the image axis normal to the seeded slice.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
            property="SeedingMode" value="1" />
        </Hints>
      </IntVectorProperty>
      <IntVectorProperty name="SeedSliceIndex" label="Seed Slice Index"
        command="SetSeedSliceIndex" number_of_elements="1" default_values="-1">
        <IntRangeDomain name="range" min="-1" />
        <Documentation>
          Seeding Mode Slice: the voxel index of the slice along Seed Slice Axis; -1 = the
          middle slice.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
            property="SeedingMode" value="1" />
        </Hints>
      </IntVectorProperty>
      <IntVectorProperty name="SeedsPerVoxel" command="SetSeedsPerVoxel" number_of_elements="1"
        default_values="1">
        <IntRangeDomain name="range" min="1" max="1000" />
        <Documentation>
          Built-in seeding: 1 = one seed at each voxel centre; N &gt; 1 = N seeds uniformly
          jittered within each voxel (clipped to the image), reproducible from Random Seed.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RandomSeed" command="SetRandomSeed" number_of_elements="1"
        default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" />
        <Documentation>
          Seed of the jitter (Seeds Per Voxel &gt; 1): the same value gives the same seeds,
          whatever the number of threads.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="IntegrationMethod" command="SetIntegrationMethod"
        number_of_elements="1" default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Euler" />
          <Entry value="1" text="Runge-Kutta 2" />
          <Entry value="2" text="Runge-Kutta 4" />
          <Entry value="3" text="Runge-Kutta 4-5 (adaptive)" />
        </EnumerationDomain>
        <Documentation>
          Euler (first order), Runge-Kutta 2 (midpoint, second order), Runge-Kutta 4 (fourth
          order), or the adaptive Runge-Kutta 4-5 (Dormand-Prince), which chooses each step
          between Minimum and Maximum Step Size so that the estimated error per step stays
          below Tolerance.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="StepUnit" command="SetStepUnit" number_of_elements="1"
        default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Millimetres" />
          <Entry value="1" text="Voxels" />
        </EnumerationDomain>
        <Documentation>
          Unit of Step Size, Minimum/Maximum Step Size and Tolerance: world units (mm), or
          multiples of the smallest voxel spacing (so that defaults suit any resolution).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="StepSize" command="SetStepSize" number_of_elements="1"
        default_values="0.5">
        <DoubleRangeDomain name="range" min="0.0001" max="10" />
        <Documentation>
          Integration step (Step Unit); the initial step of the adaptive method.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MinimumStepSize" command="SetMinimumStepSize"
        number_of_elements="1" default_values="0.01" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.0001" max="10" />
        <Documentation>
          Adaptive method: the smallest step (Step Unit). Near a stopping boundary the step
          shrinks down to this before the fiber stops.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
            property="IntegrationMethod" value="3" />
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaximumStepSize" command="SetMaximumStepSize"
        number_of_elements="1" default_values="2" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.0001" max="100" />
        <Documentation>Adaptive method: the largest step (Step Unit).</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
            property="IntegrationMethod" value="3" />
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Tolerance" command="SetTolerance" number_of_elements="1"
        default_values="0.0001">
        <DoubleRangeDomain name="range" min="1e-12" max="1" />
        <Documentation>
          Adaptive method: the largest accepted local error estimate per step (Step Unit:
          the distance between the 5th- and 4th-order solutions).
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
            property="IntegrationMethod" value="3" />
        </Hints>
      </DoubleVectorProperty>

      <IntVectorProperty name="StoppingMeasure" command="SetStoppingMeasure"
        number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="FA" />
          <Entry value="1" text="cl" />
        </EnumerationDomain>
        <Documentation>
          Anisotropy measure of the stopping test (paper Table 1): fractional anisotropy, or
          Westin's linear measure cl.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="StoppingThreshold" command="SetStoppingThreshold"
        number_of_elements="1" default_values="0.2">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          A fiber stops where the Stopping Measure of the interpolated tensor is below this
          (tested at every stage). Also the seeding threshold.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaximumAngle" command="SetMaximumAngle" number_of_elements="1"
        default_values="45">
        <DoubleRangeDomain name="range" min="0.01" max="90" />
        <Documentation>
          Degrees. A fiber stops where e1 turns by more than this between successive points
          (and between a step's start and any of its stages). 90 disables the test.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaximumLength" command="SetMaximumLength"
        number_of_elements="1" default_values="200">
        <DoubleRangeDomain name="range" min="0.001" max="10000" />
        <Documentation>
          mm, in each direction from the seed (a fiber tracked both ways is at most twice as
          long). The last step is shortened to end exactly there.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MinimumLength" command="SetMinimumLength"
        number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="10000" />
        <Documentation>mm. Fibers shorter than this (whole fiber) are discarded.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MaximumNumberOfSteps" command="SetMaximumNumberOfSteps"
        number_of_elements="1" default_values="10000" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="1000000" />
        <Documentation>The most steps in each direction from the seed.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="TrackingDirection" command="SetTrackingDirection"
        number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Both" />
          <Entry value="1" text="Forward" />
          <Entry value="2" text="Backward" />
        </EnumerationDomain>
        <Documentation>
          Both: trace +e1 and -e1 of the seed and join them into one polyline. Forward (+e1,
          sign chosen so that its largest component is positive) or Backward only.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="NegativeEigenvalueTolerance"
        command="SetNegativeEigenvalueTolerance" number_of_elements="1" default_values="0.01"
        panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          A point whose interpolated tensor has its smallest eigenvalue below -this x the
          largest |eigenvalue| is invalid: the fiber stops there (InvalidTensor). The test is
          on the interpolated tensor, so a voxel's noise is weighed with its neighbours'. NaN or
          Inf voxels stop fibers wherever they carry interpolation weight.
        </Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="OutputPrecision" label="Output Precision"
        command="SetOutputPrecision" number_of_elements="1" default_values="0"
        panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Single" />
          <Entry value="1" text="Double" />
        </EnumerationDomain>
        <Documentation>
          Precision of the points and point arrays. Single (default): float, rounded once from
          the tracker's doubles (1e-7 relative: 1e-5 mm at 100 mm), half the memory, plenty
          for display and curls. Double: the tracker's values unrounded (comparisons to the
          bit, coordinates far from the origin).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeTensors" command="SetComputeTensors"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          "Tensors": the interpolated tensor at each point (6 components XX, YY, ZZ, XY, YZ,
          XZ). Off by default: DTI Spiral Curl asks for them through the pipeline when it is
          applied to the fibers, so they are made only when something uses them.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeArcLength" command="SetComputeArcLength"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>"ArcLength": mm from the fiber's first point.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeFA" label="Compute FA" command="SetComputeFA"
        number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>"FA": fractional anisotropy at each point.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeEigenvalues" command="SetComputeEigenvalues"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>"Eigenvalues": l1 &gt;= l2 &gt;= l3 at each point.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeE1" label="Compute E1" command="SetComputeE1"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>"E1": e1 at each point, sign-continuous along the fiber.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeE2" label="Compute E2" command="SetComputeE2"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>"E2": e2, sign-continuous along the fiber.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeE3" label="Compute E3" command="SetComputeE3"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>"E3": e1 x e2 (the frame is right-handed).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeCl" label="Compute Cl" command="SetComputeCl"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>"Cl": linear anisotropy at each point.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeCp" label="Compute Cp" command="SetComputeCp"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>"Cp": planar anisotropy at each point.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeCs" label="Compute Cs" command="SetComputeCs"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>"Cs": spherical measure at each point.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeNormalizedEigenvalues"
        command="SetComputeNormalizedEigenvalues" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>"NormalizedEigenvalues": l_i / (l1 + l2 + l3) (paper Eq. (1)).</Documentation>
      </IntVectorProperty>

      <PropertyGroup label="Seeding">
        <Property name="MaskArray" />
        <Property name="SeedingMode" />
        <Property name="SeedSliceAxis" />
        <Property name="SeedSliceIndex" />
        <Property name="SeedsPerVoxel" />
        <Property name="RandomSeed" />
      </PropertyGroup>
      <PropertyGroup label="Regions of Interest">
        <Property name="IncludeRegion" />
        <Property name="ExcludeRegion" />
        <Property name="EndRegion" />
      </PropertyGroup>
      <PropertyGroup label="Integration">
        <Property name="IntegrationMethod" />
        <Property name="StepUnit" />
        <Property name="StepSize" />
        <Property name="MinimumStepSize" />
        <Property name="MaximumStepSize" />
        <Property name="Tolerance" />
      </PropertyGroup>
      <PropertyGroup label="Stopping">
        <Property name="StoppingMeasure" />
        <Property name="StoppingThreshold" />
        <Property name="MaximumAngle" />
        <Property name="MaximumLength" />
        <Property name="MinimumLength" />
        <Property name="MaximumNumberOfSteps" />
        <Property name="TrackingDirection" />
        <Property name="NegativeEigenvalueTolerance" />
      </PropertyGroup>
      <PropertyGroup label="Output">
        <Property name="OutputPrecision" />
        <Property name="ComputeTensors" />
        <Property name="ComputeArcLength" />
        <Property name="ComputeFA" />
        <Property name="ComputeEigenvalues" />
        <Property name="ComputeE1" />
        <Property name="ComputeE2" />
        <Property name="ComputeE3" />
        <Property name="ComputeCl" />
        <Property name="ComputeCp" />
        <Property name="ComputeCs" />
        <Property name="ComputeNormalizedEigenvalues" />
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="DTI" icon=":/DTIFibers/Icons/DTIFiberTracking.svg" />
        <!-- Keep the tensor volume (e.g. a colour-coded slice) visible under the fibers. -->
        <Visibility replace_input="0" />
        <!-- Fibers come up lit and shadowed (the paper's rendering), not as Surface. -->
        <RepresentationType view="RenderView" type="Illuminated Shadowed Lines" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
