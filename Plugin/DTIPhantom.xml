<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <SourceProxy name="DTIPhantom" class="vtkDTIPhantomSource" label="DTI Phantom">
      <Documentation
        long_help="Analytic diffusion tensor volume: the DTIFibers plugin's embedded default data."
        short_help="Synthetic DTI tensor volume.">
        Builds an image whose 9-component point array "Tensors" (mm^2/s) is the active tensor
        array. Patterns: the three synthetic datasets of Peeters et al. Fig. 4 (linear to planar,
        linear to spherical, rotating plane), fields with known exact fibers (concentric
        circles, helices, an oblique bundle), two crossing bundles, and a dense brain-like field
        for performance work. The box is centred at the origin; x runs left to right, y bottom to
        top. Exact formulas: docs/phantom.md.
      </Documentation>
      <IntVectorProperty name="Pattern" command="SetPattern" number_of_elements="1"
        default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Fig. 4(a): Linear to Planar" />
          <Entry value="1" text="Fig. 4(b): Linear to Spherical" />
          <Entry value="2" text="Fig. 4(c): Rotating Plane" />
          <Entry value="3" text="Circles" />
          <Entry value="4" text="Helix" />
          <Entry value="5" text="Oblique Bundle" />
          <Entry value="6" text="Crossing" />
          <Entry value="7" text="Brain-like" />
        </EnumerationDomain>
        <Documentation>
          The tensor field. Fig. 4(a): bottom to top cl goes 1 to 0 and cp 0 to 1 (cs = 0).
          Fig. 4(b): cl 1 to 0 and cs 0 to 1 (cp = 0). Fig. 4(c): cp = 1, the plane of planar
          diffusion turns from horizontal (left) to vertical (right). Circles and Helix: e1
          along concentric circles or coaxial helices around the z axis. Oblique Bundle: a
          straight bundle along Bundle Direction. Crossing: two bundles at 90 degrees.
          Brain-like: a dense union of curved and straight bundles.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Dimensions" command="SetDimensions" number_of_elements="3"
        default_values="32 32 8">
        <IntRangeDomain name="range" min="1 1 1" max="1024 1024 1024" />
        <Documentation>
          Number of voxels along x, y and z (at least 1 each, at most 1e8 in all).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Spacing" command="SetSpacing" number_of_elements="3"
        default_values="2 2 2">
        <DoubleRangeDomain name="range" min="1e-6 1e-6 1e-6" />
        <Documentation>Voxel size along x, y and z in mm (greater than 0).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MeanDiffusivity" command="SetMeanDiffusivity"
        number_of_elements="1" default_values="0.0007">
        <DoubleRangeDomain name="range" min="0" max="0.003" />
        <Documentation>
          Mean diffusivity (trace / 3) of the Fig. 4 patterns, in mm^2/s. White matter is about
          0.7e-3.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BundleEigenvalues" command="SetBundleEigenvalues"
        number_of_elements="3" default_values="0.0017 0.0005 0.0003">
        <DoubleRangeDomain name="range" min="0 0 0" max="0.003 0.003 0.003" />
        <Documentation>
          Eigenvalues l1 &gt;= l2 &gt;= l3 &gt;= 0 (mm^2/s) of the tensor in the bundles of the
          fiber patterns (Circles, Helix, Oblique Bundle, Crossing, Brain-like).
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MinimumLinearity" command="SetMinimumLinearity"
        number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="0.99" />
        <Documentation>
          Fig. 4 patterns only: the lowest linear anisotropy cl, so that e1 stays defined where
          the paper has cl = 0 (planar regions). 0 reproduces the paper exactly.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="HelixPitch" command="SetHelixPitch" number_of_elements="1"
        default_values="40">
        <DoubleRangeDomain name="range" min="0.001" max="1000" />
        <Documentation>Helix pattern only: rise per turn of the helices, in mm.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BundleDirection" command="SetBundleDirection"
        number_of_elements="3" default_values="1 2 3">
        <Documentation>
          Oblique Bundle pattern only: the bundle's direction (any non-zero vector; it is
          normalized).
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Background" command="SetBackground" number_of_elements="1"
        default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Put an isotropic tensor outside the pattern's support (see docs/phantom.md).
          Crossing and Brain-like always have it.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="BackgroundDiffusivity" command="SetBackgroundDiffusivity"
        number_of_elements="1" default_values="0.0007" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="0.003" />
        <Documentation>Diffusivity of the isotropic background, in mm^2/s.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="NoiseLevel" command="SetNoiseLevel" number_of_elements="1"
        default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          Standard deviation of the symmetric Gaussian noise added to every voxel, relative to
          the mean diffusivity (0 = no noise). Noise can make tensors non-positive-definite,
          as in real data.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="NoiseSeed" command="SetNoiseSeed" number_of_elements="1"
        default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" />
        <Documentation>
          Seed of the noise. The noise of a voxel depends only on the seed and the voxel, so
          the same seed gives the same volume whatever the number of threads.
        </Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Pattern Parameters">
        <Property name="MeanDiffusivity" />
        <Property name="BundleEigenvalues" />
        <Property name="MinimumLinearity" />
        <Property name="HelixPitch" />
        <Property name="BundleDirection" />
      </PropertyGroup>
      <PropertyGroup label="Background and Noise">
        <Property name="Background" />
        <Property name="BackgroundDiffusivity" />
        <Property name="NoiseLevel" />
        <Property name="NoiseSeed" />
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="DTI" icon=":/DTIFibers/Icons/DTIPhantom.svg" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
