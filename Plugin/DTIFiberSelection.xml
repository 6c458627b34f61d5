<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="DTIFiberSelection" class="vtkDTIFiberSelection"
      label="DTI Fiber Selection">
      <Documentation
        long_help="Keeps the fibers that pass through regions of interest (boxes, spheres, planes, cylinders, labels)."
        short_help="Select a bundle with regions of interest.">
        Keeps the fibers (lines) that meet the Include Region and every Include Label, meet
        neither the Exclude Region nor any Exclude Label, and have an end point in the End
        Region; a region set to None asks nothing. Whether a fiber passes through a region is
        decided on its segments, exactly: a 2 mm step over a thin box or a plane still counts.
        A plane as include or exclude region is the plane itself (the fiber crosses it); as end
        region it is the half-space the normal points to. The output holds the kept fibers with
        every point and cell array unchanged, and the field arrays SelectedCount and
        RejectedCount. Cells that are not lines are left out with a warning. Chain the filter
        for more regions. Semantics and speed: docs/bundles.md.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>
          Fibers: a polydata whose lines (polylines) are the fibers, in world millimetres, with
          any point and cell arrays (DTI Fiber Tracking's output, a loaded .tck, .trk or .trx).
        </Documentation>
      </InputProperty>
      <InputProperty name="Labels" command="SetInputConnection" port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData" />
        </DataTypeDomain>
        <Documentation>
          Optional. A label image (e.g. an atlas on the tensor grid): its point scalars (one
          component) are the labels; origin, spacing and direction matrix are honoured and every
          point belongs to its nearest voxel. Used by Include Labels and Exclude Labels.
        </Documentation>
        <Hints>
          <Optional />
        </Hints>
      </InputProperty>
      <ProxyProperty name="IncludeRegion" label="Include Region" command="SetIncludeRegion">
        <ProxyGroupDomain name="groups">
          <Group name="implicit_functions" />
        </ProxyGroupDomain>
        <ProxyListDomain name="proxy_list">
          <Proxy group="implicit_functions" name="None" />
          <Proxy group="implicit_functions" name="Box" />
          <Proxy group="implicit_functions" name="Sphere" />
          <Proxy group="implicit_functions" name="Plane" />
          <Proxy group="implicit_functions" name="Cylinder" />
        </ProxyListDomain>
        <Documentation>
          The fiber must pass through this region: a Box (position, rotation, length), a
          Sphere, a Plane (the fiber crosses it) or an infinite Cylinder, each with its
          interactive widget in the view. None (the default): no include region.
        </Documentation>
      </ProxyProperty>
      <ProxyProperty name="ExcludeRegion" label="Exclude Region" command="SetExcludeRegion">
        <ProxyGroupDomain name="groups">
          <Group name="implicit_functions" />
        </ProxyGroupDomain>
        <ProxyListDomain name="proxy_list">
          <Proxy group="implicit_functions" name="None" />
          <Proxy group="implicit_functions" name="Box" />
          <Proxy group="implicit_functions" name="Sphere" />
          <Proxy group="implicit_functions" name="Plane" />
          <Proxy group="implicit_functions" name="Cylinder" />
        </ProxyListDomain>
        <Documentation>
          The fiber must not pass through this region (Box, Sphere, Plane: must not cross it,
          Cylinder). None (the default): no exclude region.
        </Documentation>
      </ProxyProperty>
      <ProxyProperty name="EndRegion" label="End Region" command="SetEndRegion">
        <ProxyGroupDomain name="groups">
          <Group name="implicit_functions" />
        </ProxyGroupDomain>
        <ProxyListDomain name="proxy_list">
          <Proxy group="implicit_functions" name="None" />
          <Proxy group="implicit_functions" name="Box" />
          <Proxy group="implicit_functions" name="Sphere" />
          <Proxy group="implicit_functions" name="Plane" />
          <Proxy group="implicit_functions" name="Cylinder" />
        </ProxyListDomain>
        <Documentation>
          The fiber's first or last point must be in this region (a Plane: on the side its
          normal points to). None (the default): no end region.
        </Documentation>
      </ProxyProperty>
      <DoubleVectorProperty name="IncludeLabels" label="Include Labels"
        command="SetIncludeLabel" set_number_command="SetNumberOfIncludeLabels"
        number_of_elements="0" number_of_elements_per_command="1" repeat_command="1"
        use_index="1" animateable="0">
        <Documentation>
          Label values of the Labels image the fiber must pass through, each of them (3 and 7:
          the fibers that join label 3 and label 7). At most 64 (63 with an Include Region).
          Empty (the default): none.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ExcludeLabels" label="Exclude Labels"
        command="SetExcludeLabel" set_number_command="SetNumberOfExcludeLabels"
        number_of_elements="0" number_of_elements_per_command="1" repeat_command="1"
        use_index="1" animateable="0">
        <Documentation>
          Label values of the Labels image the fiber must not pass through, any of them. Empty
          (the default): none.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="InvertSelection" label="Invert Selection"
        command="SetInvertSelection" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Keep the fibers the regions reject, and drop the others.
        </Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="DTI" icon=":/DTIFibers/Icons/DTIFiberSelection.svg" />
        <Visibility replace_input="1" />
        <RepresentationType view="RenderView" type="Illuminated Shadowed Lines" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
