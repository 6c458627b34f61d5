/**
 * @class vtkDTIIlluminatedLinesRepresentation
 * @brief ParaView representation "Illuminated Shadowed Lines": the lines of any dataset lit by
 * the line lighting of Peeters et al. 2006 (Eqs. 2-4) and shadowed by id shadow maps (4.2).
 *
 * An own vtkPVDataRepresentation (like ParaView's Stream Lines plugin) rather than a mapper
 * swapped into the Surface representation: it owns the whole chain (input -> merged blocks ->
 * vtkDTILineAttributes -> vtkDTIIlluminatedLinesMapper -> actor), so the shadow pre-pass is
 * under its control and nothing depends on vtkCompositePolyDataMapper2, which VTK 9.3
 * deprecates and 9.5 removes. Colour, opacity, line width, material and transform properties
 * have the Surface representation's names and are shared with it in the XML, so the usual
 * controls drive them.
 *
 * The shadow maps are the view's: added to a view, the mapper joins the view renderer's casters
 * (vtkDTILineShadowCasters), so the lines of every Illuminated Shadowed Lines representation in
 * the view shadow each other. They hold the lines each process renders: in builtin and
 * client/server sessions that is all of them; a data-parallel render server would shadow with
 * the local lines only.
 */
#pragma once

#include "DTIFibersRepresentationsModule.h" // for export macro

#include <vtkPVDataRepresentation.h>
#include <vtkSmartPointer.h>
#include <vtkWeakPointer.h> // for LastDelivered

#include <initializer_list> // for Finite

class vtkDTIIlluminatedLinesMapper;
class vtkDTILineAttributes;
class vtkDataSet;
class vtkMergeBlocks;
class vtkPVLODActor;
class vtkProperty;
class vtkScalarsToColors;

class DTIFIBERSREPRESENTATIONS_EXPORT vtkDTIIlluminatedLinesRepresentation
  : public vtkPVDataRepresentation
{
public:
  static vtkDTIIlluminatedLinesRepresentation* New();
  vtkTypeMacro(vtkDTIIlluminatedLinesRepresentation, vtkPVDataRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  int ProcessViewRequest(vtkInformationRequestKey* request_type, vtkInformation* inInfo,
    vtkInformation* outInfo) override;
  void SetVisibility(bool visible) override;

  ///@{
  /// Colouring (the Surface representation's ColorArrayName, LookupTable, MapScalars,
  /// InterpolateScalarsBeforeMapping).
  void SetInputArrayToProcess(
    int idx, int port, int connection, int fieldAssociation, const char* name) override;
  using Superclass::SetInputArrayToProcess;
  void SetLookupTable(vtkScalarsToColors* table);
  void SetMapScalars(int mapScalars);
  void SetInterpolateScalarsBeforeMapping(int interpolate);
  ///@}

  ///@{
  /// Forwarded to the vtkProperty (Eq. 2: ka = Ambient, kd = Diffuse, ks = Specular,
  /// n = SpecularPower).
  void SetAmbientColor(double r, double g, double b);
  void SetDiffuseColor(double r, double g, double b);
  void SetSpecularColor(double r, double g, double b);
  void SetAmbient(double value);
  void SetDiffuse(double value);
  void SetSpecular(double value);
  void SetSpecularPower(double value);
  void SetLineWidth(double width);
  void SetOpacity(double opacity);
  ///@}

  ///@{
  /// Forwarded to the actor.
  void SetPosition(double x, double y, double z);
  void SetScale(double x, double y, double z);
  void SetOrientation(double x, double y, double z);
  void SetOrigin(double x, double y, double z);
  void SetUserTransform(const double matrix[16]);
  void SetPickable(int pickable);
  ///@}

  ///@{
  /// Forwarded to the mapper (vtkDTIIlluminatedLinesMapper documents them). ShadowMapSize
  /// below MinimumShadowMapSize (0 and negative included) becomes MinimumShadowMapSize, with a
  /// warning.
  void SetLineLighting(bool on);
  void SetTangentColoring(bool on);
  void SetEnableShadows(bool on);
  void SetShadowMapSize(int size);
  static constexpr int MinimumShadowMapSize = 256; ///< the property's range: 256 to 16384
  void SetShadowLineWidthFactor(double factor);
  void SetShadowStrength(double strength);
  void SetLightMode(int mode);
  void SetLightAzimuth(double degrees);
  void SetLightElevation(double degrees);
  void SetLightDirection(double x, double y, double z);
  /// How many times the shadow map has been rendered (tests and benchmarks).
  int GetShadowMapRenderCount();
  ///@}

  vtkDTIIlluminatedLinesMapper* GetMapper();

protected:
  vtkDTIIlluminatedLinesRepresentation();
  ~vtkDTIIlluminatedLinesRepresentation() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  bool AddToView(vtkView* view) override;
  bool RemoveFromView(vtkView* view) override;
  /// Tangents and ids are computed only for the features that use them.
  void UpdateLineAttributeSwitches();

  /// Resolves the delivered piece to the dataset whose lines are drawn (nullptr: none).
  vtkDataSet* LinesToDraw(vtkDataObject* delivered);

  /// The piece handed to the view: a flat vtkMultiBlockDataSet of the input's leaves, never
  /// null and of the same type on every process (client/server delivery needs both).
  vtkSmartPointer<vtkDataObject> Cache;
  vtkWeakPointer<vtkDataObject> LastDelivered;
  vtkMTimeType LastDeliveredMTime = 0;
  vtkSmartPointer<vtkMergeBlocks> MergeBlocks;
  vtkSmartPointer<vtkDTILineAttributes> LineAttributes;
  vtkSmartPointer<vtkDTIIlluminatedLinesMapper> Mapper;
  vtkSmartPointer<vtkProperty> Property;
  vtkSmartPointer<vtkPVLODActor> Actor;
  double DataBounds[6];

private:
  /// True when every value is finite; otherwise a warning that names `property` (the value is
  /// ignored, the property keeps its previous value): a NaN would reach the shaders.
  bool Finite(const char* property, std::initializer_list<double> values);


  vtkDTIIlluminatedLinesRepresentation(const vtkDTIIlluminatedLinesRepresentation&) = delete;
  void operator=(const vtkDTIIlluminatedLinesRepresentation&) = delete;
};
