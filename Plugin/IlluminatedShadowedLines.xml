<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <!-- The representation itself. Colour, material, opacity, line width and transform
         properties carry the Surface representation's names: the Extensions below share them
         with it, so ParaView's usual controls drive these lines too. -->
    <RepresentationProxy name="IlluminatedShadowedLinesRepresentation"
      class="vtkDTIIlluminatedLinesRepresentation"
      processes="client|renderserver|dataserver"
      si_class="vtkSIProxy">
      <Documentation
        short_help="Lines lit as lines and shadowed by id shadow maps (Peeters et al. 2006).">
        Draws the line and polyline cells of the data (fibers, streamlines) with the line
        lighting of Peeters et al. 2006, Eqs. 2-4 (ka, kd, ks and n are ParaView's Ambient,
        Diffuse, Specular and Specular Power), and shadows cast from line to line with an id
        shadow map (section 4.2): a line never shadows itself. Other cells are not drawn.
      </Documentation>

      <InputProperty name="Input" command="SetInputConnection">
        <DataTypeDomain name="input_type" composite_data_supported="1">
          <DataType value="vtkDataSet" />
          <DataType value="vtkCompositeDataSet" />
        </DataTypeDomain>
        <InputArrayDomain name="input_array_any" attribute_type="any" />
        <Documentation>The data whose lines are drawn.</Documentation>
      </InputProperty>

      <IntVectorProperty name="Visibility" command="SetVisibility" number_of_elements="1"
        default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Whether the lines are shown.</Documentation>
      </IntVectorProperty>

      <!-- ParaView's colouring. -->
      <StringVectorProperty name="ColorArrayName" command="SetInputArrayToProcess"
        number_of_elements="5" element_types="0 0 0 0 2" default_values="0 0 0 0 ">
        <RepresentedArrayListDomain name="array_list" input_domain_name="input_array_any">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </RepresentedArrayListDomain>
        <Documentation>
          The point or cell array the lines are coloured by, through the lookup table; none
          gives the solid colour. Tangent Coloring overrides it.
        </Documentation>
      </StringVectorProperty>
      <ProxyProperty name="LookupTable" command="SetLookupTable">
        <ProxyGroupDomain name="groups">
          <Group name="lookup_tables" />
        </ProxyGroupDomain>
        <Documentation>The lookup table that maps the colour array to colours.</Documentation>
      </ProxyProperty>
      <IntVectorProperty name="MapScalars" command="SetMapScalars" number_of_elements="1"
        default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>
          Map the colour array through the lookup table; off uses an unsigned char array of
          3 or 4 components directly as colours.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="InterpolateScalarsBeforeMapping"
        command="SetInterpolateScalarsBeforeMapping" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Interpolate the array along the lines before mapping it to colours.</Documentation>
      </IntVectorProperty>

      <!-- Material: the coefficients of Eq. 2. -->
      <DoubleVectorProperty name="AmbientColor" command="SetAmbientColor" number_of_elements="3"
        default_values="1 1 1">
        <DoubleRangeDomain name="range" min="0 0 0" max="1 1 1" />
        <Documentation>Colour of the ambient term (solid colouring).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="DiffuseColor" command="SetDiffuseColor" number_of_elements="3"
        default_values="1 1 1">
        <DoubleRangeDomain name="range" min="0 0 0" max="1 1 1" />
        <Documentation>Colour of the diffuse term (solid colouring).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SpecularColor" command="SetSpecularColor"
        number_of_elements="3" default_values="1 1 1">
        <DoubleRangeDomain name="range" min="0 0 0" max="1 1 1" />
        <Documentation>Colour of the specular highlight.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Ambient" command="SetAmbient" number_of_elements="1"
        default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          ka of Eq. 2: the part of the colour independent of the light; what shadowed parts
          keep at full Shadow Strength. ParaView's default 0 leaves lines pointing at the
          light black; about 0.2 gives the paper's look.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Diffuse" command="SetDiffuse" number_of_elements="1"
        default_values="1">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>kd of Eq. 2, multiplying L.N = sqrt(1 - (L.T)^2) (Eq. 3).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Specular" command="SetSpecular" number_of_elements="1"
        default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>ks of Eq. 2, multiplying (V.R)^n, V.R from Eq. 4.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SpecularPower" command="SetSpecularPower"
        number_of_elements="1" default_values="100">
        <DoubleRangeDomain name="range" min="0" max="100" />
        <Documentation>n of Eq. 2, the shininess.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Opacity" command="SetOpacity" number_of_elements="1"
        default_values="1">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          Opacity of the lines. Shadows treat every line as opaque: translucent lines cast
          full shadows and are shadowed like the others.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="LineWidth" command="SetLineWidth" number_of_elements="1"
        default_values="1">
        <DoubleRangeDomain name="range" min="1" max="64" />
        <Documentation>Width of the lines on screen, in pixels.</Documentation>
      </DoubleVectorProperty>

      <!-- Transform and picking. -->
      <DoubleVectorProperty name="Position" command="SetPosition" number_of_elements="3"
        default_values="0 0 0">
        <DoubleRangeDomain name="range" />
        <Documentation>Translation of the lines.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Scale" command="SetScale" number_of_elements="3"
        default_values="1 1 1">
        <DoubleRangeDomain name="range" />
        <Documentation>Scale of the lines along x, y, z.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Orientation" command="SetOrientation" number_of_elements="3"
        default_values="0 0 0">
        <DoubleRangeDomain name="range" />
        <Documentation>Rotation of the lines about x, y, z, in degrees.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Origin" command="SetOrigin" number_of_elements="3"
        default_values="0 0 0">
        <DoubleRangeDomain name="range" />
        <Documentation>Centre of rotation and scaling.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="UserTransform" command="SetUserTransform"
        argument_is_array="1" number_of_elements="16"
        default_values="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1">
        <Documentation>A 4x4 matrix applied after Position, Orientation and Scale.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Pickable" command="SetPickable" number_of_elements="1"
        default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Whether the lines can be picked and selected.</Documentation>
      </IntVectorProperty>

      <!-- Own properties: line lighting. -->
      <IntVectorProperty name="LineLighting" command="SetLineLighting" number_of_elements="1"
        default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>
          Light the lines as lines (Eqs. 2-4): a line has a plane of normals, and the one in
          the plane of the tangent and the light is used. Off draws flat colours (the paper's
          "no lighting").
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="TangentColoring" command="SetTangentColoring"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Colour each point by its local tangent direction, |T| as RGB in the data's
          coordinates (x red, y green, z blue; paper Fig. 2), instead of the colour array.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="LightMode" command="SetLightMode" number_of_elements="1"
        default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Follow Camera" />
          <Entry value="1" text="Fixed in World" />
        </EnumerationDomain>
        <Documentation>
          Where the (directional, white) light is. Follow Camera: near the camera, offset by
          Light Azimuth and Light Elevation so that shadows are visible (the paper's setting;
          the shadow map is redrawn when the camera moves). Fixed in World: shining from Light
          Direction; the shadow map stays valid while the camera moves. The view's own lights
          do not light these lines.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="LightAzimuth" command="SetLightAzimuth"
        number_of_elements="1" default_values="20">
        <DoubleRangeDomain name="range" min="-90" max="90" />
        <Documentation>
          Follow Camera: the light is this many degrees to the right of the view direction
          (negative: to the left).
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
            property="LightMode" value="0" />
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="LightElevation" command="SetLightElevation"
        number_of_elements="1" default_values="20">
        <DoubleRangeDomain name="range" min="-90" max="90" />
        <Documentation>
          Follow Camera: the light is this many degrees above the view direction (negative:
          below).
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
            property="LightMode" value="0" />
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="LightDirection" command="SetLightDirection"
        number_of_elements="3" default_values="1 1 1">
        <Documentation>
          Fixed in World: the direction toward the light, in world coordinates (any finite,
          non-zero vector; it is normalized).
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
            property="LightMode" value="1" />
        </Hints>
      </DoubleVectorProperty>

      <!-- Own properties: shadows. -->
      <IntVectorProperty name="EnableShadows" command="SetEnableShadows" number_of_elements="1"
        default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>
          Lines cast shadows on each other (section 4.2). The light's view is drawn into a
          shadow map that stores, per texel, the fiber and segment of the nearest line; a
          fragment is shadowed only when another fiber, or a distant part of its own fiber, is
          stored in front of it, so lines never shadow themselves, not even at the joints
          between their segments. The shadow map is the view's: every Illuminated Shadowed Lines
          representation in the view with shadows on casts into it and reads it, so datasets
          shadow each other (one map per light; on a data-parallel render, with every rank's
          lines). Off: no shadow pass, texture or shader code, and these lines cast no shadow
          on the others.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ShadowMapSize" command="SetShadowMapSize" number_of_elements="1"
        default_values="2048">
        <IntRangeDomain name="range" min="256" max="16384" />
        <Documentation>
          Texels per side of the square shadow map (the paper: up to 4096). Larger maps give
          sharper shadow edges at the same place, up to about 1.5-3 texels per view pixel across
          the data's bounding sphere (beyond, edges are as sharp as the view's pixels and the map
          only costs memory and time; docs/rendering.md); memory is 12 bytes per texel. Clamped
          to the GL's maximum texture size; sizes below 256 (0 and negative ones included, which
          Python and state files can set) become 256, with a warning; a map that does not fit
          in the memory the process can still get (a software GL keeps it in main memory) is
          halved until it does, with a warning. The view's map is as large as the largest size
          its representations ask for.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
            property="EnableShadows" value="1" />
        </Hints>
      </IntVectorProperty>
      <DoubleVectorProperty name="ShadowLineWidthFactor" command="SetShadowLineWidthFactor"
        number_of_elements="1" default_values="1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.1" max="16" />
        <Documentation>
          The paper's r, relative: at 1 the lines are drawn into the shadow map just wide
          enough for their shadows to be as thick as the lines on screen (whatever the map
          size); larger values cast thicker shadows.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
            property="EnableShadows" value="1" />
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ShadowStrength" command="SetShadowStrength"
        number_of_elements="1" default_values="0.6">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          How much of the diffuse and specular light a shadow takes away: 0 none, 1 all (only
          the ambient term is left).
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
            property="EnableShadows" value="1" />
        </Hints>
      </DoubleVectorProperty>
      <IntVectorProperty name="ShadowMapRenderCount" command="GetShadowMapRenderCount"
        information_only="1">
        <SimpleIntInformationHelper />
        <Documentation>
          How many times the shadow map has been drawn (for tests and benchmarks: with a light
          fixed in the world, orbiting the camera must not redraw it).
        </Documentation>
      </IntVectorProperty>
    </RepresentationProxy>

    <!-- The "Illuminated Shadowed Lines" entry of the Representation combo box, for polygonal
         data and unstructured grids (both can carry lines). -->
    <Extension name="GeometryRepresentation">
      <RepresentationType subproxy="IlluminatedShadowedLinesRepresentation"
        text="Illuminated Shadowed Lines" />
      <SubProxy>
        <Proxy name="IlluminatedShadowedLinesRepresentation" proxygroup="representations"
          proxyname="IlluminatedShadowedLinesRepresentation" />
        <ShareProperties subproxy="SurfaceRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="Line Lighting">
            <Property name="LineLighting" />
            <Property name="TangentColoring" />
            <Property name="LightMode" />
            <Property name="LightAzimuth" />
            <Property name="LightElevation" />
            <Property name="LightDirection" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                property="Representation" value="Illuminated Shadowed Lines" />
            </Hints>
          </PropertyGroup>
          <PropertyGroup label="Line Shadows">
            <Property name="EnableShadows" />
            <Property name="ShadowMapSize" />
            <Property name="ShadowLineWidthFactor" />
            <Property name="ShadowStrength" />
            <Property name="ShadowMapRenderCount" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                property="Representation" value="Illuminated Shadowed Lines" />
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>

    <Extension name="UnstructuredGridRepresentation">
      <RepresentationType subproxy="IlluminatedShadowedLinesRepresentation"
        text="Illuminated Shadowed Lines" />
      <SubProxy>
        <Proxy name="IlluminatedShadowedLinesRepresentation" proxygroup="representations"
          proxyname="IlluminatedShadowedLinesRepresentation" />
        <ShareProperties subproxy="SurfaceRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="Line Lighting">
            <Property name="LineLighting" />
            <Property name="TangentColoring" />
            <Property name="LightMode" />
            <Property name="LightAzimuth" />
            <Property name="LightElevation" />
            <Property name="LightDirection" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                property="Representation" value="Illuminated Shadowed Lines" />
            </Hints>
          </PropertyGroup>
          <PropertyGroup label="Line Shadows">
            <Property name="EnableShadows" />
            <Property name="ShadowMapSize" />
            <Property name="ShadowLineWidthFactor" />
            <Property name="ShadowStrength" />
            <Property name="ShadowMapRenderCount" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                property="Representation" value="Illuminated Shadowed Lines" />
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
