<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <SourceProxy name="DynapackReader"
                 class="vtkDynapackReader"
                 label="Dynapack Reader">
      <Documentation short_help="Reads a Dynapack (.dpk) animation."
                     long_help="Reads a Dynapack compressed animated triangle mesh as a temporal polydata.">
        Reads a Dynapack (.dpk) file: an animated triangle mesh with fixed
        connectivity. Every stored frame is a time step; the output has the
        original points (within the error bound given in the field data
        DynapackMaxError), cells and data arrays. In parallel each process
        reads its share of the file's pieces; the point and cell arrays
        DynapackPointIds and DynapackCellIds then give the file's numbers.
      </Documentation>
      <StringVectorProperty name="FileName"
                            animateable="0"
                            command="SetFileName"
                            number_of_elements="1"
                            panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The .dpk file to read.</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="TimestepValues"
                            information_only="1"
                            repeatable="1">
        <TimeStepsInformationHelper/>
        <Documentation>The times stored in the file.</Documentation>
      </DoubleVectorProperty>
      <StringVectorProperty name="PointArrayInfo"
                            information_only="1">
        <ArraySelectionInformationHelper attribute_name="Point"/>
      </StringVectorProperty>
      <StringVectorProperty name="PointArrayStatus"
                            command="SetPointArrayStatus"
                            number_of_elements="0"
                            repeat_command="1"
                            number_of_elements_per_command="2"
                            element_types="2 0"
                            information_property="PointArrayInfo">
        <ArraySelectionDomain name="array_list">
          <RequiredProperties>
            <Property name="PointArrayInfo" function="ArrayList"/>
          </RequiredProperties>
        </ArraySelectionDomain>
        <Documentation>The point arrays to read; the others are not decoded.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="CellArrayInfo"
                            information_only="1">
        <ArraySelectionInformationHelper attribute_name="Cell"/>
      </StringVectorProperty>
      <StringVectorProperty name="CellArrayStatus"
                            command="SetCellArrayStatus"
                            number_of_elements="0"
                            repeat_command="1"
                            number_of_elements_per_command="2"
                            element_types="2 0"
                            information_property="CellArrayInfo">
        <ArraySelectionDomain name="array_list">
          <RequiredProperties>
            <Property name="CellArrayInfo" function="ArrayList"/>
          </RequiredProperties>
        </ArraySelectionDomain>
        <Documentation>The cell arrays to read; the others are not decoded.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="DecodedFrameCacheSize"
                         command="SetDecodedFrameCacheSize"
                         number_of_elements="1"
                         default_values="256"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>
          Memory for decoded frames, in MiB: steps already seen (and those
          decoded on the way to a jump) come back without decoding.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfThreads"
                         command="SetNumberOfThreads"
                         number_of_elements="1"
                         default_values="0"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>
          Threads decoding a file's pieces at once when one process reads
          the whole file, or in a file of one piece a frame's positions
          and arrays at once (0: the machine's cores).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MaxErrorInfo"
                            command="GetMaxError"
                            information_only="1">
        <SimpleDoubleInformationHelper/>
        <Documentation>Bound on every coordinate's error in the file.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="NumberOfPiecesInFile"
                         command="GetNumberOfPiecesInFile"
                         information_only="1">
        <SimpleIntInformationHelper/>
        <Documentation>Pieces the file is split into (1: none).</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="NumberOfFramesDecoded"
                            command="GetNumberOfFramesDecoded"
                            information_only="1">
        <SimpleIdTypeInformationHelper/>
        <Documentation>Frames decoded since the file was opened (scrubbing cost).</Documentation>
      </IdTypeVectorProperty>
      <IntVectorProperty name="NumberOfOpens"
                         command="GetNumberOfOpens"
                         information_only="1">
        <SimpleIntInformationHelper/>
        <Documentation>Times the file has been opened.</Documentation>
      </IntVectorProperty>
      <Hints>
        <ReaderFactory extensions="dpk"
                       file_description="Dynapack Animation Files"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
