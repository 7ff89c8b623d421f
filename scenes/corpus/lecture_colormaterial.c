/* The lecture's example #4, colormaterial.c, as its slides give it (OCR errors of the seed
 * mended, nothing else; the framework it runs in is lecture_main.h). */
#include "lecture_main.h"

/* Color to change and use */
GLfloat diffuseMaterial[4] = { 0.5, 0.5, 0.5, 1.0 };

void keyboard_model( unsigned char key, int x, int y){
  switch (key) {
  case 'r':
  case 'R':
    diffuseMaterial[0] += 0.1;
    if (diffuseMaterial[0] > 1.0)
      diffuseMaterial[0] = 0.0;
    break;
  case 'g':
  case 'G':
    diffuseMaterial[1] += 0.1;
    if (diffuseMaterial[1] > 1.0)
      diffuseMaterial[1] = 0.0;
    break;
  case 'b':
  case 'B':
    diffuseMaterial[2] += 0.1;
    if (diffuseMaterial[2] > 1.0)
      diffuseMaterial[2] = 0.0;
    break;
  default:
    break;
  }
  glutPostRedisplay();
}

/* Initialize material property, light source, lighting model,
 * and depth buffer.
 */
void colormaterial_init() {
GLfloat mat_specular[] = { 1.0, 1.0, 1.0, 1.0 };
GLfloat light_position[] = { 1.0, 1.0, 1.0, 0.0 };

glMaterialfv(GL_FRONT, GL_DIFFUSE, diffuseMaterial);

glMaterialfv(GL_FRONT, GL_SPECULAR, mat_specular);
glMaterialf(GL_FRONT, GL_SHININESS, 25.0 );

glLightfv(GL_LIGHT0, GL_POSITION, light_position);

glEnable(GL_RESCALE_NORMAL);
glEnable(GL_LIGHTING);

glEnable(GL_LIGHT0);

glColorMaterial(GL_FRONT, GL_DIFFUSE);
glEnable(GL_COLOR_MATERIAL);
}

/* De-init */

void colormaterial_fin() {
glDisable(GL_COLOR_MATERIAL);
glDisable(GL_LIGHTING);

glDisable(GL_LIGHT0);
glDisable(GL_RESCALE_NORMAL);

}

void init_model() {
glClearColor( 0.0, 0.0, 0.0, 0.0 );
}
void colormaterial_display( void )
{
glColor4fv(diffuseMaterial);
glutSolidSphere( 0.8, 20, 16 );
}

void display_model() {
colormaterial_init();

colormaterial_display();
colormaterial_fin();

}
