<?xml version="1.0" encoding="UTF-8"?>
<ISO11783_TaskData VersionMajor="4" VersionMinor="2" DataTransferOrigin="1"><PFD A="PFD1" C="Field 1" D="20000" E="CTR1"><PLN A="1"><LSG A="1"><PNT A="2" C="50.0" D="10.0"/><PNT A="2" C="50.0" D="10.002"/><PNT A="2" C="50.001" D="10.002"/><PNT A="2" C="50.001" D="10.0"/></LSG></PLN></PFD></ISO11783_TaskData>
