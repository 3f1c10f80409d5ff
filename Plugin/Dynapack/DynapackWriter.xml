<ServerManagerConfiguration>
  <ProxyGroup name="writers">
    <WriterProxy name="DynapackWriter"
                 class="vtkDynapackWriter"
                 label="Dynapack Writer"
                 supports_parallel="1">
      <Documentation short_help="Writes every time step into one Dynapack (.dpk) file.">
        Writes a data set with fixed connectivity, every time step, into one
        compressed Dynapack file. Points are quantized (QuantizationBits over
        the first step's bounding box, or MaxError) unless Lossless is on;
        cells are kept exactly; point and cell arrays are coded losslessly,
        or within ArrayTolerances; field data and string arrays are kept as
        they are. Input that is not polydata (unstructured grids, multiblock
        data from Exodus, OpenFOAM or LS-DYNA readers) is written as its
        outer surface, the blocks appended with their index in the cell
        array BlockId.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" panel_visibility="never">
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataSet"/>
          <DataType value="vtkCompositeDataSet"/>
        </DataTypeDomain>
        <Documentation>The data to write.</Documentation>
      </InputProperty>
      <StringVectorProperty name="FileName"
                            command="SetFileName"
                            number_of_elements="1"
                            panel_visibility="never">
        <Documentation>The .dpk file to write.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="Predictor"
                         command="SetPredictor"
                         number_of_elements="1"
                         default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Space"/>
          <Entry value="1" text="Time"/>
          <Entry value="2" text="ELP"/>
          <Entry value="3" text="Replica"/>
          <Entry value="4" text="Auto"/>
        </EnumerationDomain>
        <Documentation>
          How each vertex is predicted: Space (parallelogram in the frame),
          Time (previous frame), ELP (extended Lorenzo, exact for
          translations), Replica (exact for rigid motion with uniform
          scaling) or Auto (per step, whichever of time, space, ELP, a mean
          of the neighbours' motion or a fitted blend leaves the smallest
          residuals; decodes more slowly).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="QuantizationBits"
                         command="SetQuantizationBits"
                         number_of_elements="1"
                         default_values="12">
        <IntRangeDomain name="range" min="1" max="30"/>
        <Documentation>
          Bits per coordinate over the largest extent of the first time
          step's bounding box. Ignored when MaxError is above 0.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MaxError"
                            command="SetMaxError"
                            number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>
          Bound on the error of every coordinate, in data units. When above 0
          it wins over QuantizationBits.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Lossless"
                         command="SetLossless"
                         number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>
          Keep the points bit-exact (float or double as given) instead of
          quantizing them. Arrays keep their own setting (ArrayTolerances).
        </Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="ArrayTolerances"
                            command="SetArrayTolerances"
                            number_of_elements="1"
                            default_values="">
        <Documentation>
          Per-array tolerances: "NAME=ABS;NAME2=rel:REL;*=rel:REL". ABS bounds
          every value's error in data units; rel:REL bounds it by REL times
          the array's range over all steps; * applies to every array not
          named. Empty (the default): every array lossless. Integer arrays
          are always lossless.
        </Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="KeyframeInterval"
                         command="SetKeyframeInterval"
                         number_of_elements="1"
                         default_values="0"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>
          Every KeyframeInterval-th frame is coded alone so that a jump in
          time decodes at most that many frames (0: only the first frame).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ReferenceWindow"
                         command="SetReferenceWindow"
                         number_of_elements="1"
                         default_values="1"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="255"/>
        <Documentation>
          How many frames back a frame may be predicted from. 1 (the
          paper's scheme) predicts each frame from the one before; more lets
          a looped or periodic animation be coded from its last cycle, and a
          reader then holds up to that many frames more.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="WriteAllTimeSteps"
                         command="SetWriteAllTimeSteps"
                         number_of_elements="1"
                         default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Write every input time step into the file.</Documentation>
      </IntVectorProperty>
      <Hints>
        <WriterFactory extensions="dpk"
                       file_description="Dynapack Animation Files"/>
      </Hints>
    </WriterProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
