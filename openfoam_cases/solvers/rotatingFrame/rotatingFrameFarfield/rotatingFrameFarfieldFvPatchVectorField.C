/*---------------------------------------------------------------------------*\
    monocopter: far field of a body spinning in still air, rotating frame.
\*---------------------------------------------------------------------------*/

#include "rotatingFrameFarfieldFvPatchVectorField.H"
#include "rotatingFrameModel.H"
#include "addToRunTimeSelectionTable.H"
#include "volFields.H"

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::rotatingFrameFarfieldFvPatchVectorField::
rotatingFrameFarfieldFvPatchVectorField
(
    const fvPatch& p,
    const DimensionedField<vector, volMesh>& iF
)
:
    fixedValueFvPatchVectorField(p, iF),
    inertialVelocity_(Zero)
{}


Foam::rotatingFrameFarfieldFvPatchVectorField::
rotatingFrameFarfieldFvPatchVectorField
(
    const fvPatch& p,
    const DimensionedField<vector, volMesh>& iF,
    const dictionary& dict
)
:
    fixedValueFvPatchVectorField(p, iF, dict),
    inertialVelocity_
    (
        dict.lookupOrDefault<vector>("inertialVelocity", Zero)
    )
{}


Foam::rotatingFrameFarfieldFvPatchVectorField::
rotatingFrameFarfieldFvPatchVectorField
(
    const rotatingFrameFarfieldFvPatchVectorField& ptf,
    const fvPatch& p,
    const DimensionedField<vector, volMesh>& iF,
    const fvPatchFieldMapper& mapper
)
:
    fixedValueFvPatchVectorField(ptf, p, iF, mapper),
    inertialVelocity_(ptf.inertialVelocity_)
{}


Foam::rotatingFrameFarfieldFvPatchVectorField::
rotatingFrameFarfieldFvPatchVectorField
(
    const rotatingFrameFarfieldFvPatchVectorField& ptf
)
:
    fixedValueFvPatchVectorField(ptf),
    inertialVelocity_(ptf.inertialVelocity_)
{}


Foam::rotatingFrameFarfieldFvPatchVectorField::
rotatingFrameFarfieldFvPatchVectorField
(
    const rotatingFrameFarfieldFvPatchVectorField& ptf,
    const DimensionedField<vector, volMesh>& iF
)
:
    fixedValueFvPatchVectorField(ptf, iF),
    inertialVelocity_(ptf.inertialVelocity_)
{}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::rotatingFrameFarfieldFvPatchVectorField::updateCoeffs()
{
    if (updated())
    {
        return;
    }

    const word& name = rotatingFrameModel::dictName;
    if (db().foundObject<rotatingFrameModel>(name))
    {
        const rotatingFrameModel& frame =
            db().lookupObject<rotatingFrameModel>(name);

        // The inertial velocity in the frame's axes minus (relative
        // formulation only) the frame velocity, at the time being solved for
        const scalar t = db().time().value();
        if (frame.absolute())
        {
            operator==(frame.toFrame(inertialVelocity_, t));
        }
        else
        {
            tmp<vectorField> tU(-frame.velocity(patch().Cf(), t));
            if (mag(inertialVelocity_) > 0)
            {
                tU.ref() += frame.toFrame(inertialVelocity_, t);
            }
            operator==(tU);
        }
    }

    fixedValueFvPatchVectorField::updateCoeffs();
}


void Foam::rotatingFrameFarfieldFvPatchVectorField::write(Ostream& os) const
{
    fvPatchVectorField::write(os);
    if (mag(inertialVelocity_) > 0)
    {
        os.writeEntry("inertialVelocity", inertialVelocity_);
    }
    writeEntry("value", os);
}


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{
    makePatchTypeField
    (
        fvPatchVectorField,
        rotatingFrameFarfieldFvPatchVectorField
    );
}

// ************************************************************************* //
