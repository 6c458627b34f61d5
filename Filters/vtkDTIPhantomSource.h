/**
 * @class vtkDTIPhantomSource
 * @brief Analytic diffusion tensor volumes: the plugin's embedded default data.
 *
 * Produces a vtkImageData whose point array "Tensors" (9 components, row-major, mm^2/s) is the
 * active tensor array. The patterns reproduce the synthetic data of Peeters et al. (Fig. 4 (a),
 * (b), (c)), give fields with known exact fibers (circles, helices, an oblique bundle) for
 * accuracy tests, a crossing, and a dense brain-like field for performance work. The formulas
 * are in docs/phantom.md and in the VTK-free core (Filters/Core/DTIPhantom.h), which this class
 * only wraps. Deterministic: the optional noise depends on NoiseSeed and the voxel only.
 */
#pragma once

#include "DTIFibersFiltersModule.h" // for export macro

#include <vtkImageAlgorithm.h>

class DTIFIBERSFILTERS_EXPORT vtkDTIPhantomSource : public vtkImageAlgorithm
{
public:
  static vtkDTIPhantomSource* New();
  vtkTypeMacro(vtkDTIPhantomSource, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;


  enum PatternType
  {
    LINEAR_TO_PLANAR = 0,
    LINEAR_TO_SPHERICAL = 1,
    ROTATING_PLANE = 2,
    CIRCLES = 3,
    HELIX = 4,
    OBLIQUE_BUNDLE = 5,
    CROSSING = 6,
    BRAIN_LIKE = 7
  };

  ///@{
  /// Which field to generate (PatternType). Default LINEAR_TO_PLANAR (paper Fig. 4 (a)).
  vtkSetMacro(Pattern, int);
  vtkGetMacro(Pattern, int);
  ///@}

  ///@{
  /// Number of voxels along x, y, z (each >= 1). Default 32 x 32 x 8.
  vtkSetVector3Macro(Dimensions, int);
  vtkGetVector3Macro(Dimensions, int);
  ///@}

  ///@{
  /// Voxel size in mm (each > 0). Default 2 mm. The box is centred at the origin.
  vtkSetVector3Macro(Spacing, double);
  vtkGetVector3Macro(Spacing, double);
  ///@}

  ///@{
  /// Mean diffusivity (trace / 3) of the Fig. 4 patterns, mm^2/s. Default 0.7e-3.
  vtkSetMacro(MeanDiffusivity, double);
  vtkGetMacro(MeanDiffusivity, double);
  ///@}

  ///@{
  /// Eigenvalues l1 >= l2 >= l3 >= 0 of the bundle tensor of the fiber patterns, mm^2/s.
  /// Default (1.7, 0.5, 0.3) e-3.
  vtkSetVector3Macro(BundleEigenvalues, double);
  vtkGetVector3Macro(BundleEigenvalues, double);
  ///@}

  ///@{
  /// Fig. 4 patterns: lowest linearity cl, in [0, 1), so that e1 stays defined where the paper
  /// has cl = 0. Default 0 (the paper exactly).
  vtkSetMacro(MinimumLinearity, double);
  vtkGetMacro(MinimumLinearity, double);
  ///@}

  ///@{
  /// Helix pattern: rise per turn, mm (> 0). Default 40.
  vtkSetMacro(HelixPitch, double);
  vtkGetMacro(HelixPitch, double);
  ///@}

  ///@{
  /// Oblique bundle pattern: direction of the bundle (non-zero; normalized). Default (1, 2, 3).
  vtkSetVector3Macro(BundleDirection, double);
  vtkGetVector3Macro(BundleDirection, double);
  ///@}

  ///@{
  /// Isotropic tensor outside the pattern's support. Default off.
  vtkSetMacro(Background, bool);
  vtkGetMacro(Background, bool);
  vtkBooleanMacro(Background, bool);
  ///@}

  ///@{
  /// Diffusivity of the isotropic background, mm^2/s (>= 0). Default 0.7e-3.
  vtkSetMacro(BackgroundDiffusivity, double);
  vtkGetMacro(BackgroundDiffusivity, double);
  ///@}

  ///@{
  /// Standard deviation of the symmetric noise added to every voxel, relative to the mean
  /// diffusivity (>= 0; 0 = none). Default 0.
  vtkSetMacro(NoiseLevel, double);
  vtkGetMacro(NoiseLevel, double);
  ///@}

  ///@{
  /// Seed of the deterministic noise (>= 0). Default 0.
  vtkSetMacro(NoiseSeed, int);
  vtkGetMacro(NoiseSeed, int);
  ///@}

protected:
  vtkDTIPhantomSource();
  ~vtkDTIPhantomSource() override = default;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkDTIPhantomSource(const vtkDTIPhantomSource&) = delete;
  void operator=(const vtkDTIPhantomSource&) = delete;

  bool CheckParameters();

  int Pattern = LINEAR_TO_PLANAR;
  int Dimensions[3] = { 32, 32, 8 };
  double Spacing[3] = { 2.0, 2.0, 2.0 };
  double MeanDiffusivity = 0.7e-3;
  double BundleEigenvalues[3] = { 1.7e-3, 0.5e-3, 0.3e-3 };
  double MinimumLinearity = 0.0;
  double HelixPitch = 40.0;
  double BundleDirection[3] = { 1.0, 2.0, 3.0 };
  bool Background = false;
  double BackgroundDiffusivity = 0.7e-3;
  double NoiseLevel = 0.0;
  int NoiseSeed = 0;
};
