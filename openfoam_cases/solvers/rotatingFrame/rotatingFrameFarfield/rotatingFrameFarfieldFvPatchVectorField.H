/*---------------------------------------------------------------------------*\
    monocopter: far field of a body spinning in still air, rotating frame.

Class
    Foam::rotatingFrameFarfieldFvPatchVectorField

Description
    Fixed relative velocity of a boundary where the fluid moves at a uniform
    velocity V (default zero: still air) fixed in the inertial frame, seen
    from the frame of rotatingFrameModel (constant/rotatingFrameProperties):

        Urel = R(-theta(t)) V - Omega(t) x r_perp      [m/s]

    with r_perp the position from the axis, theta(t) = int_0^t omega dt the
    angle the frame has turned (frame and inertial axes coincide at t = 0),
    re-evaluated at every time step from the frame's Function1 omega(t).
    Use it on the far field of a vehicle in still air (V = 0, hover), in a
    climb or descent (V along the axis: constant in the frame) or in a wind
    (V across the axis: rotates in the frame), and on walls at rest in the
    inertial frame.  Walls fixed in the rotating frame (the vehicle) take the
    stock noSlip condition on Urel.  A fixed value on every face: keep the
    far field far when V crosses it.

    With 'formulation absolute' (the field is the absolute velocity U) the
    value is R(-theta(t)) V alone; list the patch in nonRotatingPatches.

    When no rotatingFrameModel is registered (a utility reading the field)
    the stored value is kept.

Usage
    \verbatim
    farfield
    {
        type    rotatingFrameFarfield;
        inertialVelocity (0 0 0);    // optional V [m/s], inertial components
        value   uniform (0 0 0);     // initial value
    }
    \endverbatim

\*---------------------------------------------------------------------------*/

#ifndef rotatingFrameFarfieldFvPatchVectorField_H
#define rotatingFrameFarfieldFvPatchVectorField_H

#include "fixedValueFvPatchFields.H"

namespace Foam
{

class rotatingFrameFarfieldFvPatchVectorField
:
    public fixedValueFvPatchVectorField
{
    // Private data

        //- Uniform velocity of the fluid in the inertial frame [m/s]
        vector inertialVelocity_;


public:

    TypeName("rotatingFrameFarfield");


    // Constructors

        rotatingFrameFarfieldFvPatchVectorField
        (
            const fvPatch&,
            const DimensionedField<vector, volMesh>&
        );

        rotatingFrameFarfieldFvPatchVectorField
        (
            const fvPatch&,
            const DimensionedField<vector, volMesh>&,
            const dictionary&
        );

        rotatingFrameFarfieldFvPatchVectorField
        (
            const rotatingFrameFarfieldFvPatchVectorField&,
            const fvPatch&,
            const DimensionedField<vector, volMesh>&,
            const fvPatchFieldMapper&
        );

        rotatingFrameFarfieldFvPatchVectorField
        (
            const rotatingFrameFarfieldFvPatchVectorField&
        );

        virtual tmp<fvPatchVectorField> clone() const
        {
            return tmp<fvPatchVectorField>
            (
                new rotatingFrameFarfieldFvPatchVectorField(*this)
            );
        }

        rotatingFrameFarfieldFvPatchVectorField
        (
            const rotatingFrameFarfieldFvPatchVectorField&,
            const DimensionedField<vector, volMesh>&
        );

        virtual tmp<fvPatchVectorField> clone
        (
            const DimensionedField<vector, volMesh>& iF
        ) const
        {
            return tmp<fvPatchVectorField>
            (
                new rotatingFrameFarfieldFvPatchVectorField(*this, iF)
            );
        }


    // Member Functions

        virtual void updateCoeffs();

        virtual void write(Ostream&) const;
};


} // End namespace Foam

#endif
