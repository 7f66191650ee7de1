xof 0303txt 0032
// regression: Latin-1 letters in object names (exporters write umlauts and accents)
Material Café_Müller {
 1;1;1;1;;
 0;
 0;0;0;;
 0;0;0;;
}
