<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="DTISpiralCurl" class="vtkDTISpiralCurl" label="DTI Spiral Curl">
      <Documentation
        long_help="Spiral curves around DTI fibers that show the tensor's second and third eigendirections (Peeters et al. 2006, section 5)."
        short_help="Spiral curls around fibers (paper Eqs. 8-11).">
        Replaces every fiber F(t) by the curve C(t) = F(t) + a2 cos(W t) e2 + a3 sin(W t) e3
        (Eq. 11), where t is the arc length along the fiber plus a random phase per fiber,
        W the Frequency, e2 and e3 the second and third eigenvectors of the tensor at each
        vertex (signs chosen so that the curve has no jumps), and a2, a3 the amplitudes: A times
        the normalized eigenvalues (Eq. 10) by default. Linear diffusion gives a straight line,
        planar diffusion a sine in the diffusion plane, spherical diffusion a helix. Fibers with
        too few vertices per turn are resampled (position and tensor interpolated linearly);
        point arrays are carried over (interpolated at inserted vertices), cell arrays passed.
        Tensors with NaN/Inf entries or without positive eigenvalues give no displacement;
        where e2 or e3 are undetermined (isotropic or equal eigenvalues) the previous vertex's
        frame is carried on. Details: docs/spiral-curl.md.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" />
        <Documentation>
          Fibers as polylines with a tensor point array, e.g. the output of DTI Fiber Tracking,
          or a multiblock / partitioned dataset of them (the output then has the same blocks,
          the fibers numbered across the blocks for their phases).
        </Documentation>
      </InputProperty>
      <StringVectorProperty name="Tensors" label="Tensors" command="SetInputArrayToProcess"
        number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Tensors" input_domain_name="input_array"
          none_string="(active tensors)">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          The tensor point array (9 components row-major, or 6 as XX, YY, ZZ, XY, YZ, XZ).
          Defaults to the active tensors; "(active tensors)" takes whatever the input's active
          tensors are when the filter runs (DTI Fiber Tracking makes its Tensors when this
          filter is applied to its fibers, so they need not exist when the filter is created).
        </Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="Amplitude" command="SetAmplitude"
        number_of_elements="1" default_values="2">
        <DoubleRangeDomain name="range" min="0" max="10" />
        <Documentation>
          A: the maximum displacement of the curve from the fiber, in world units (mm). The
          actual amplitudes are A times the normalized eigenvalues, so at most A / 2 along e2
          (planar tensor) and A / 3 for a sphere. Allowed: 0 to 1e6 (the slider shows 0 to 10).
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Frequency" command="SetFrequency"
        number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0.01" max="10" />
        <Documentation>
          W: radians per world unit (mm) of arc length along the fiber; one turn of the spiral
          is 2 pi / W long (6.28 mm at the default 1). Must be above 0 (at most 1e6).
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="RandomPhase" command="SetRandomPhase" number_of_elements="1"
        default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>
          Gives every fiber its own phase t0 (uniform over one turn), so that neighbouring curls
          do not move in lockstep (the paper's t0). Off: all curls start at phase 0.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RandomSeed" command="SetRandomSeed" number_of_elements="1"
        default_values="0">
        <Documentation>
          Seed of the per-fiber phases. The phase of a fiber depends only on the seed and the
          fiber's index, so the same seed gives the same curls on every run and thread count.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="enabled_state"
            property="RandomPhase" value="1" />
        </Hints>
      </IntVectorProperty>
      <IntVectorProperty name="SamplesPerTurn" command="SetSamplesPerTurn" number_of_elements="1"
        default_values="16">
        <IntRangeDomain name="range" min="3" max="64" />
        <Documentation>
          The fewest vertices the curve has per turn: fiber segments longer than
          2 pi / (W SamplesPerTurn) are split, with positions and tensors interpolated linearly.
          Fibers that are already that dense keep exactly their vertices. Allowed: 3 to 1000.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="AmplitudeMapping" command="SetAmplitudeMapping"
        number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Normalized Eigenvalues (Eq. 10)" />
          <Entry value="1" text="Cp Range" />
        </EnumerationDomain>
        <Documentation>
          How the amplitudes follow the tensor. Normalized Eigenvalues (the paper's Eq. 10):
          a2 = A l2 / (l1 + l2 + l3), a3 = A l3 / (l1 + l2 + l3). Cp Range (the paper's section 7
          suggestion, for data whose cp lies in a known range): writing Eq. 10 as
          a2 = A (cs / 3 + cp / 2), a3 = A cs / 3, cp is replaced by its position s in Cp Range
          (0 at the low end or below, 1 at the high end or above), so that small differences of
          cp inside that range show as large differences of flattening.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="CpRange" label="Cp Range" command="SetCpRange"
        number_of_elements="2" default_values="0 1">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          [low, high] of the Cp Range mapping, 0 &lt;= low &lt; high &lt;= 1. [0, 1] is Eq. 10.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
            property="AmplitudeMapping" value="1" />
        </Hints>
      </DoubleVectorProperty>
      <IntVectorProperty name="ComputeDisplacement" command="SetComputeDisplacement"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Adds the point array "Displacement": the vector from the fiber to the curve
          (3 components, mm).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="CacheAnalysis" command="SetCacheAnalysis" number_of_elements="1"
        default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          Keeps the eigen-analysis of the last input (80 bytes per output vertex), so that
          changing only Amplitude, Random Phase or Random Seed redraws the curls with about 10
          times less CPU time. The input, the amplitude mapping or Cp Range, or a Frequency or
          Samples Per Turn that changes the resampling, make it analyse again. Off: nothing is
          kept between runs.
        </Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Curl">
        <Property name="Amplitude" />
        <Property name="Frequency" />
        <Property name="AmplitudeMapping" />
        <Property name="CpRange" />
      </PropertyGroup>
      <PropertyGroup label="Phase and Sampling">
        <Property name="RandomPhase" />
        <Property name="RandomSeed" />
        <Property name="SamplesPerTurn" />
      </PropertyGroup>
      <PropertyGroup label="Output">
        <Property name="ComputeDisplacement" />
        <Property name="CacheAnalysis" />
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="DTI" icon=":/DTIFibers/Icons/DTISpiralCurl.svg" />
        <!-- Curls come up lit and shadowed (the paper's rendering), not as Surface. -->
        <RepresentationType view="RenderView" type="Illuminated Shadowed Lines" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
