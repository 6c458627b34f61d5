<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="DTITractProfile" class="vtkDTITractProfile" label="DTI Tract Profile">
      <Documentation
        long_help="The tract profile of a bundle: a point array (FA, MD, ...) summarized node by node along the bundle, with the AFQ weighting of DIPY's afq_profile."
        short_help="Profile a scalar along a fiber bundle (AFQ / DIPY afq_profile).">
        Resamples every fiber to Number Of Nodes points at equal arc length, with the chosen
        point array interpolated linearly along the fiber, orients the fibers consistently
        (as the bundle's first fiber, or with the end nearer to a point first), and weights
        each fiber at each node by its inverse Mahalanobis distance to the bundle's points at
        that node (the AFQ weighting of Yeatman et al. 2012, exactly as DIPY 1.6's
        gaussian_weights). The first output is a table with one row per node (Node, Position
        along the core fiber in mm, the weighted Mean and Standard Deviation, Median,
        Percentile5, Percentile95, Fiber Count), shown in a Line Chart View; the second the
        core fiber (the mean of the oriented fibers) with the same columns as point arrays.
        Fibers of fewer than 2 points or zero length are left out and counted (field data
        SkippedFibers); NaN values are left out of the nodes they reach. Details and the
        comparison with DIPY: docs/bundles.md.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1" />
        <Documentation>
          A bundle of fibers as polylines with a one-component point array: DTI Fiber
          Tracking's output (FA), a loaded tractogram with a probed or computed scalar, or a
          selection of either.
        </Documentation>
      </InputProperty>
      <StringVectorProperty name="Scalars" label="Scalars" command="SetInputArrayToProcess"
        number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars"
          input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          The point array to profile (one component: FA, MD, cl, a probed scalar). Defaults to
          the active point scalars (FA on DTI Fiber Tracking's output); with none chosen, the
          filter takes FA when the fibers have it, else the active point scalars.
        </Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="NumberOfNodes" command="SetNumberOfNodes" number_of_elements="1"
        default_values="100">
        <IntRangeDomain name="range" min="2" max="1000" />
        <Documentation>
          Points each fiber is resampled to, at equal arc length (ends kept): the rows of the
          profile. 100 is AFQ's and DIPY's default. Allowed: 2 to 10000 (the slider shows up to
          1000); other values give an error.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Orientation" command="SetOrientation" number_of_elements="1"
        default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="As First Fiber" />
          <Entry value="1" text="Towards Point" />
        </EnumerationDomain>
        <Documentation>
          How the fibers are oriented, so that node 0 is the same end of the bundle for every
          fiber. As First Fiber (DIPY's orient_by_streamline): a fiber is reversed when its
          points (at 12 equal arc-length samples) are on the whole nearer to the first fiber's
          reversed than to the first fiber's own. Towards Point: the end of each fiber nearer to
          Orient Towards becomes node 0 (e.g. a point near the brain stem for the corticospinal
          tract, so that profiles of different subjects start at the same end).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="OrientTowards" label="Orient Towards"
        command="SetOrientTowards" number_of_elements="3" default_values="0 0 0">
        <Documentation>
          The point (world coordinates, mm) whose nearer fiber ends become node 0 with
          Orientation Towards Point (a NaN or infinite coordinate gives an error).
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
            property="Orientation" value="1" />
        </Hints>
      </DoubleVectorProperty>
      <OutputPort name="Profile" index="0" id="port0">
        <Documentation>
          One row per node: Node, Position (mm along the core fiber), Mean (weighted),
          StandardDeviation (weighted), Median, Percentile5, Percentile95, FiberCount.
        </Documentation>
      </OutputPort>
      <OutputPort name="Core Fiber" index="1" id="port1">
        <Documentation>
          The core fiber (mean of the oriented resampled fibers) as one polyline, with the
          profile's columns as point arrays (coloured by Mean).
        </Documentation>
      </OutputPort>
      <Hints>
        <ShowInMenu category="DTI" icon=":/DTIFibers/Icons/DTITractProfile.svg" />
        <View type="XYChartView" port="0" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
